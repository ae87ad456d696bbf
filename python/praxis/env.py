"""praxis environments as Gymnasium environments.

Every id of praxis's registry has a class here (``PandaReach-v0`` → ``PandaReach_v0``),
registered with Gymnasium as ``praxis/<id>`` when ``praxis`` is imported. The env steps in
Rust; this class only converts between Gymnasium's types and the native env.
"""

from __future__ import annotations

from typing import Any, Optional

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from . import _praxis
from ._config import SEED_LIMIT


class PraxisEnv(gym.Env[np.ndarray, np.ndarray]):
    """A praxis environment (``praxis_id`` names it) with Gymnasium's contract.

    * Keyword arguments are the env's config keys (``praxis env list`` and ``docs/python.md``
      list them), typed as Python values: ``dof=["SHOULDER", "ELBOW"]``, ``timestep=0.02``,
      ``observe_gripper=True``. An unknown key or a bad value raises ``ValueError`` naming it.
    * Observations and actions are ``float64`` ``Box`` spaces: what the Rust env produces.
    * ``reset(seed=s)`` re-seeds the env; later unseeded resets continue that stream. A first
      reset without a seed draws one from ``self.np_random`` (seeded from OS entropy, as
      Gymnasium does).
    * ``reset(options=…)`` takes ``target`` (x, y, z), ``initial_joints`` and
      ``initial_velocities`` where the task has them.
    * Time limits are Gymnasium's ``TimeLimit``, applied by ``gymnasium.make`` (the id's
      ``max_episode_steps``).

    Args:
        render_mode: one of the id's ``metadata["render_modes"]`` (``"rgb_array"`` where
            the env renders) or ``None``.
        **config: the env's config keys.

    Raises:
        ValueError: an unknown config key, a bad value, or an unsupported render mode.
        TypeError: ``PraxisEnv`` itself built instead of a registered subclass.
    """

    praxis_id: str = ""
    metadata: dict[str, Any] = {"render_modes": [], "render_fps": 25.0}

    def __init__(self, render_mode: Optional[str] = None, **config: Any) -> None:
        if not self.praxis_id:
            raise TypeError("use a registered subclass, e.g. gymnasium.make('praxis/PandaReach-v0')")
        modes = type(self).metadata["render_modes"]
        if render_mode is not None and render_mode not in modes:
            raise ValueError(f"{self.praxis_id}: render_mode={render_mode!r} is not supported (supported: {modes})")
        settings = dict(config)
        if render_mode is not None:
            settings["render_mode"] = render_mode
        self._env = _praxis.Env(self.praxis_id, settings)
        self.render_mode = render_mode
        self.metadata = {"render_modes": list(modes), "render_fps": float(self._env.render_fps)}
        low, high = self._env.observation_bounds
        self.observation_space = spaces.Box(low, high, dtype=np.float64)
        low, high = self._env.action_bounds
        self.action_space = spaces.Box(low, high, dtype=np.float64)
        self._seeded = False

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        """Start an episode.

        Args:
            seed: re-seeds the env (a non-negative integer); ``None`` continues the stream.
            options: ``target``, ``initial_joints``, ``initial_velocities`` where the task
                has them.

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
        return self._env.reset(seed, options)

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
        return self._env.step(a)

    def render(self):
        """The frame for ``render_mode`` (an ``H × W × 3`` uint8 array for ``rgb_array``),
        or ``None`` without a render mode."""
        return self._env.render()

    def close(self) -> None:
        """Release the env's resources; a closed env can be garbage-collected."""
        self._env.close()


def _class_name(env_id: str) -> str:
    return env_id.replace("-", "_")


def _make_classes() -> dict[str, type]:
    """One class per registered id, its metadata from the registry (no env is built)."""
    classes = {}
    for env_id, description, _, render_modes, render_fps in _praxis.registry():
        meta = {"render_modes": list(render_modes), "render_fps": float(render_fps)}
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
