"""praxis environments as Gymnasium environments.

Every id of praxis's registry has a class here (``PandaReach-v0`` → ``PandaReach_v0``),
registered with Gymnasium as ``praxis/<id>`` when ``praxis`` is imported. The env steps in
Rust; this class only converts between Gymnasium's types and the native env.
"""

from __future__ import annotations

from typing import Any, Optional

import gymnasium as gym
import numpy as np

from . import _praxis
from ._config import SEED_LIMIT, native_settings, native_spaces
from ._goal import goal_call, split


class PraxisEnv(gym.Env[np.ndarray, np.ndarray]):
    """A praxis environment (``praxis_id`` names it) with Gymnasium's contract.

    * Keyword arguments are the env's config keys (``praxis env list`` and ``docs/python.md``
      list them), typed as Python values: ``dof=["SHOULDER", "ELBOW"]``, ``timestep=0.02``,
      ``observe_gripper=True``. An unknown key or a bad value raises ``ValueError`` naming it.
    * Observations and actions are ``Box`` spaces of ``dtype``: by default ``float64`` (what
      the Rust env produces, bit for bit) and ``float32`` for the goal-conditioned envs
      (as panda-gym's). A goal-conditioned env (``PandaPush-v3`` and the other panda-gym
      tasks) observes a ``Dict`` of ``observation``, ``achieved_goal`` and
      ``desired_goal`` and has ``compute_reward``, ``compute_terminated`` and
      ``compute_truncated`` over goal pairs, as gymnasium-robotics' ``GoalEnv``. The
      physics runs in ``float64`` whatever the dtype.
    * ``reset(seed=s)`` re-seeds the env; later unseeded resets continue that stream. A first
      reset without a seed draws one from ``self.np_random`` (seeded from OS entropy, as
      Gymnasium does).
    * ``reset(options=…)`` takes ``target`` (x, y, z), ``object`` (x, y, z),
      ``initial_joints`` and ``initial_velocities`` where the task has them.
      ``PandaEnv-v0`` and ``PandaTargetEnv-v0`` start at the rest pose, at rest, for every
      seed (``PandaEnv-v0``'s reset observation does not depend on it); those two options
      give a varied start.
    * Time limits are Gymnasium's ``TimeLimit``, applied by ``gymnasium.make`` (the id's
      ``max_episode_steps``).

    Args:
        render_mode: one of the id's ``metadata["render_modes"]`` (``"rgb_array"`` where
            the env renders; ``"human"``, a live Rerun viewer, needs ``praxis[viewer]``) or
            ``None``.
        dtype: ``"float32"`` or ``"float64"`` for the spaces, observations and actions;
            ``None``: ``float32`` on goal-conditioned envs, ``float64`` elsewhere.
        **config: the env's config keys.

    Raises:
        ValueError: an unknown config key, a bad value, an unsupported render mode or dtype.
        TypeError: ``PraxisEnv`` itself built instead of a registered subclass.
    """

    praxis_id: str = ""
    metadata: dict[str, Any] = {"render_modes": [], "render_fps": 25.0}

    def __init__(self, render_mode: Optional[str] = None, dtype: Any = None, **config: Any) -> None:
        if not self.praxis_id:
            raise TypeError("use a registered subclass, e.g. gymnasium.make('praxis/PandaReach-v0')")
        modes = type(self).metadata["render_modes"]
        settings = native_settings(self.praxis_id, modes, render_mode, config)
        if render_mode == "human":
            # The native env does not draw: the live viewer shows its views.
            del settings["render_mode"]
        self._env = _praxis.Env(self.praxis_id, settings)
        self._human = _open_viewer(self) if render_mode == "human" else None
        self.render_mode = render_mode
        self.metadata = {"render_modes": list(modes), "render_fps": float(self._env.render_fps)}
        self._layout = self._env.goal_layout
        self.dtype, self.observation_space, self.action_space = native_spaces(self.praxis_id, self._env, dtype)
        self._seeded = False

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        """Start an episode.

        Args:
            seed: re-seeds the env (a non-negative integer); ``None`` continues the stream.
            options: ``target``, ``object``, ``initial_joints``, ``initial_velocities``
                where the task has them.

        Returns:
            tuple: ``(obs, info)``.

        Raises:
            ValueError: a negative seed, an unknown option or a bad option value (named).
        """
        super().reset(seed=seed)
        if seed is None and not self._seeded:
            seed = int(self.np_random.integers(0, SEED_LIMIT))
        if seed is not None:
            if seed < 0:
                raise ValueError(f"seed must be non-negative, got {seed}")
            self._seeded = True
        obs, info = self._env.reset(seed, options)
        if self._human is not None:
            self._human.reset(self.praxis_id, seed, info, None)
        return self._obs(obs), info

    def step(self, action):
        """Apply one action.

        Args:
            action: an array of the action space's shape (values outside its bounds are
                clipped or refused as the env's config says).

        Returns:
            tuple: ``(obs, reward, terminated, truncated, info)``; ``info["is_success"]``
            where the task defines success.

        Raises:
            ValueError: the action has the wrong length or a non-finite value.
            praxis.PraxisError: ``step`` before ``reset``.
        """
        a = np.ascontiguousarray(action, dtype=np.float64).reshape(-1)
        obs, reward, terminated, truncated, info = self._env.step(a)
        if self._human is not None:
            self._human.stepped(reward, info, None)
        return self._obs(obs), reward, terminated, truncated, info

    def _obs(self, flat: np.ndarray):
        if self._layout is None:
            return flat.astype(self.dtype, copy=False)
        return split(self._layout, flat, dtype=self.dtype)

    # The goal functions exist only on goal-conditioned envs: on a flat one the attribute
    # lookup raises AttributeError, so ``hasattr(env, "compute_reward")`` (how
    # Stable-Baselines3's checker and HER tell a goal env) is False there.
    def _goal_method(self, name: str):
        if self._layout is None:
            raise AttributeError(f"{self.praxis_id} is not goal-conditioned: it has no {name}")
        return getattr(self, f"_{name}")

    compute_reward = property(lambda self: self._goal_method("compute_reward"))
    compute_reward.__doc__ = "The goal-conditioned env's reward function (see ``_compute_reward``)."
    compute_terminated = property(lambda self: self._goal_method("compute_terminated"))
    compute_terminated.__doc__ = "The goal-conditioned env's termination (see ``_compute_terminated``)."
    compute_truncated = property(lambda self: self._goal_method("compute_truncated"))
    compute_truncated.__doc__ = "The goal-conditioned env's truncation (see ``_compute_truncated``)."

    def _compute_reward(self, achieved_goal, desired_goal, info=None) -> np.ndarray:
        """``compute_reward``: the reward of reaching ``achieved_goal`` when ``desired_goal``
        was the goal.

        Args:
            achieved_goal: goals of shape ``(…, 3)``.
            desired_goal: the same shape.
            info: ignored (the reward depends on the goals alone), as panda-gym's.

        Returns:
            np.ndarray: ``float32`` rewards of the leading shape (0-d for one pair).

        Raises:
            ValueError: shapes that differ, or non-finite goals.
        """
        return goal_call(self._env, "compute_reward", achieved_goal, desired_goal, np.float32)

    def _compute_terminated(self, achieved_goal, desired_goal, info=None) -> np.ndarray:
        """``compute_terminated``: whether reaching ``achieved_goal`` ends the episode
        (``bool``, the leading shape)."""
        return goal_call(self._env, "compute_terminated", achieved_goal, desired_goal, bool)

    def _compute_truncated(self, achieved_goal, desired_goal, info=None) -> np.ndarray:
        """``compute_truncated``: whether the goal pair cuts the episode short: never (the
        time limit is Gymnasium's ``TimeLimit``)."""
        return goal_call(self._env, "compute_truncated", achieved_goal, desired_goal, bool)

    def render(self):
        """The frame for ``render_mode`` (an ``H × W × 3`` uint8 array for ``rgb_array``),
        or ``None`` without a render mode and in ``human`` mode (whose viewer is updated by
        every ``reset`` and ``step``)."""
        return self._env.render()

    def close(self) -> None:
        """Release the env's resources; a closed env can be garbage-collected."""
        if self._human is not None:
            self._human.logger.flush()
        self._env.close()

    def __getstate__(self) -> dict:
        # A copy does not share or reopen the live viewer.
        state = dict(self.__dict__)
        state["_human"] = None
        return state


def _open_viewer(env: PraxisEnv):
    """``render_mode="human"``: a Rerun viewer (one listening, else one spawned) that every
    reset and step logs into (``praxis.wrappers``; needs ``praxis[viewer]``)."""
    from .wrappers import SceneLogger, _import_rerun, _Logged

    rr = _import_rerun()
    rec = rr.RecordingStream("praxis")
    rec.send_recording_name(env.praxis_id)
    rec.spawn()
    return _Logged(env._env, SceneLogger(rec))


def _class_name(env_id: str) -> str:
    return env_id.replace("-", "_")


def _make_classes() -> dict[str, type]:
    """One class per registered id, its metadata from the registry (no env is built)."""
    classes = {}
    for env_id, description, _, render_modes, render_fps in _praxis.registry():
        # "human": a live Rerun viewer (praxis.wrappers), for every id: each has a view.
        meta = {"render_modes": [*render_modes, "human"], "render_fps": float(render_fps)}
        name = _class_name(env_id)
        classes[env_id] = type(
            name,
            (PraxisEnv,),
            {
                "praxis_id": env_id,
                "metadata": meta,
                "__module__": __name__,
                "__qualname__": name,
                "__doc__": f"praxis's {env_id}: {description}.",
            },
        )
    return classes


ENV_CLASSES: dict[str, type] = _make_classes()
globals().update({cls.__name__: cls for cls in ENV_CLASSES.values()})
