"""Scripted experts for panda-gym's six tasks, written against the observation alone.

Each reads the observation layout that panda-gym and praxis share (docs/env.md), so one
expert drives ``praxis/PandaPickAndPlace-v3`` and panda-gym's own ``PandaPickAndPlace-v3``
alike::

    import gymnasium as gym
    import praxis
    from praxis.experts import Expert

    env = gym.make("praxis/PandaPickAndPlace-v3")
    expert = Expert("PandaPickAndPlace-v3")
    obs, info = env.reset(seed=0)
    expert.reset()
    while True:
        obs, reward, terminated, truncated, info = env.step(expert(obs))
        if terminated or truncated:
            break

The experts are praxis's Rust ones (``praxis env run … --policy expert``, ``praxis env
record``); the module documentation of ``praxis_env::tasks::panda_gym::Expert`` says what
each does. The ``Joints`` ids' experts use the robot model (PyBullet's pose IK on the
Panda's kinematics) to turn end-effector moves into joint moves.
"""

from __future__ import annotations

from typing import Any, Mapping, Union

import numpy as np

from . import _praxis

__all__ = ["Expert", "flat_observation"]

_KEYS = ("observation", "achieved_goal", "desired_goal")


def flat_observation(obs: Union[Mapping[str, Any], np.ndarray]) -> np.ndarray:
    """A goal env's observation dict as one flat ``float64`` vector (``observation``,
    ``achieved_goal``, ``desired_goal`` end to end); a flat array passes through. A dict
    without those keys is a ``ValueError`` naming the missing one."""
    if isinstance(obs, Mapping):
        for k in _KEYS:
            if k not in obs:
                raise ValueError(f"observation dict has no key {k!r} (expected {', '.join(_KEYS)})")
        return np.concatenate([np.asarray(obs[k], dtype=np.float64).ravel() for k in _KEYS])
    return np.asarray(obs, dtype=np.float64).ravel()


class Expert:
    """The scripted expert of one panda-gym task id (``PandaStack-v3``, ``praxis/PandaFlip-v3``,
    …; the ``Dense`` ids share their sparse twin's). An unknown id is a ``ValueError``."""

    def __init__(self, env_id: str) -> None:
        self.env_id = env_id
        self._expert = _praxis.Expert(env_id)

    def reset(self) -> None:
        """Forget the episode (call it after each ``env.reset``)."""
        self._expert.reset()

    def __call__(self, obs: Union[Mapping[str, Any], np.ndarray]) -> np.ndarray:
        """The action (``float32``, in the env's action space) for one observation: a goal
        env's dict or its flat vector."""
        return self._expert.act(flat_observation(obs)).astype(np.float32)

    def predict(self, obs, state=None, episode_start=None, deterministic: bool = True):
        """Stable-Baselines3's policy call for one observation: ``(action, None)``."""
        return self(obs), None
