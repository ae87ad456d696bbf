"""A native vector env: ``gymnasium.make_vec("praxis/<id>", num_envs=N,
vectorization_mode="vector_entry_point")``.

All sub-envs step in Rust on rayon threads with the GIL released; observations, rewards
and flags are written into arrays allocated once. Autoreset follows Gymnasium 1.x:
``NEXT_STEP`` (default) or ``SAME_STEP`` (``final_obs`` / ``final_info`` in the infos).
"""

from __future__ import annotations

from typing import Any, Optional, Sequence, Union

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space

from . import _praxis
from ._box import BoundedBox
from ._config import SEED_LIMIT, native_settings, native_spaces, resolve_schedule, resolve_threads
from ._goal import goal_call, split


class PraxisVectorEnv(gym.vector.VectorEnv):
    """``num_envs`` copies of praxis env ``env_id`` stepped together in Rust.

    Args:
        env_id: a praxis id, e.g. ``"PandaReach-v0"`` (without the ``praxis/`` namespace).
        num_envs: number of sub-envs.
        max_episode_steps: the time limit of each sub-env (``None``: the registry's).
        autoreset_mode: ``AutoresetMode.NEXT_STEP`` (default) or ``AutoresetMode.SAME_STEP``.
        render_mode: ``"rgb_array"`` (where the env renders): :meth:`render` returns each
            sub-env's frame, as Gymnasium's ``SyncVectorEnv``; or ``None``.
        copy: return fresh observation, reward and flag arrays from every call (``True``,
            the default, as Gymnasium's vector envs). ``False`` returns the same arrays each
            time, overwritten by the next call, and saves the copies: only for a caller that
            copies what it keeps (a learner that stores the returned arrays, as RLlib's env
            runner does, learns from overwritten data).
        dtype: ``"float32"`` or ``"float64"`` for the spaces, observations and actions
            (``None``: ``float32`` on goal-conditioned envs, ``float64`` elsewhere, as
            ``gymnasium.make``'s envs).
        threads: step the sub-envs on a pool of this many worker threads of the vector
            env's own (``None``: rayon's global pool, one thread per core or
            ``RAYON_NUM_THREADS``). Fewer than the cores leaves cores to what runs beside
            it, e.g. PyTorch's threads in the same process (docs/python.md).
        schedule: ``"adaptive"`` (the default: each step runs on the worker threads or on
            the calling thread alone, whichever its timings show to be faster under the
            machine's load; the slower way runs again for a few steps every 64), ``"parallel"``
            or ``"serial"``. Results do not depend on it.
        **config: the env's config keys, as for ``gymnasium.make``.

    Sub-env ``i`` is seeded ``seed + i`` by ``reset(seed=seed)``; a list of seeds gives one
    per sub-env. Results do not depend on the number of threads.

    A goal-conditioned env's observations are a dict of ``num_envs × k`` arrays
    (``observation``, ``achieved_goal``, ``desired_goal``; allocated once where
    ``copy=False``), and ``compute_reward`` / ``compute_terminated`` score goal pairs.
    """

    def __init__(
        self,
        env_id: str,
        num_envs: int = 1,
        max_episode_steps: Optional[int] = None,
        autoreset_mode: Union[str, AutoresetMode] = AutoresetMode.NEXT_STEP,
        render_mode: Optional[str] = None,
        copy: bool = True,
        dtype: Any = None,
        threads: Optional[int] = None,
        schedule: str = "adaptive",
        **config: Any,
    ) -> None:
        modes = [m for i, _, _, ms, _ in _praxis.registry() if i == env_id for m in ms]
        settings = native_settings(env_id, modes, render_mode, config)
        mode = AutoresetMode(autoreset_mode)
        if mode not in (AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP):
            raise ValueError(f"autoreset_mode={mode.value!r}: praxis supports NextStep and SameStep")
        if not isinstance(num_envs, (int, np.integer)) or num_envs < 1:
            raise ValueError(f"num_envs must be a positive integer, got {num_envs!r}")
        if max_episode_steps is None:
            max_episode_steps = {i: m for i, _, m, _, _ in _praxis.registry()}.get(env_id)
        if max_episode_steps is not None:
            settings["max_episode_steps"] = int(max_episode_steps)
        self._env = _praxis.VectorEnv(
            env_id,
            settings,
            int(num_envs),
            mode == AutoresetMode.SAME_STEP,
            resolve_threads(threads),
            resolve_schedule(schedule),
        )
        self.praxis_id = env_id
        self.num_envs = int(num_envs)
        self.autoreset_mode = mode
        self.render_mode = render_mode
        self._copy = copy
        self._layout = self._env.goal_layout
        self.dtype, self.single_observation_space, self.single_action_space = native_spaces(env_id, self._env, dtype)
        if self._layout is None:
            self._dict_obs = None
            # float32: one array converted into at every call where copy=False.
            self._flat_obs = np.zeros((self.num_envs, *self.single_observation_space.shape), self.dtype)
        else:
            self._dict_obs = {key: np.zeros((self.num_envs, b - a), dtype=self.dtype) for key, a, b in self._layout}
        self.metadata = {
            "render_modes": modes,
            "render_fps": float(self._env.render_fps),
            "autoreset_mode": mode,
        }
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        # batch_space's Box, as a BoundedBox (the same bounds and generator, a fast sample).
        batched = batch_space(self.single_action_space, self.num_envs)
        self.action_space = BoundedBox(batched.low, batched.high, dtype=batched.dtype, seed=batched.np_random)
        self._seeded = False
        self._closed = False

    def reset(
        self,
        *,
        seed: Optional[Union[int, Sequence[Optional[int]]]] = None,
        options: Optional[dict] = None,
    ):
        """Reset every sub-env.

        Args:
            seed: one integer (sub-env ``i`` gets ``seed + i``), one per sub-env (``None``
                continues that env's stream), or ``None``.
            options: not supported by the native vector env (must be empty).

        Returns:
            tuple: ``(obs, infos)``: ``num_envs × obs_dim`` observations (a dict of them
            for a goal-conditioned env) and the infos merged as Gymnasium's vector envs
            merge them.

        Raises:
            ValueError: options given, a negative seed, or a seed list of the wrong length.
            praxis.PraxisError: the vector env is closed.
        """
        if options:
            raise ValueError(f"the native vector env takes no reset options, got {sorted(options)}")
        if isinstance(seed, (int, np.integer)):
            # As Gymnasium's vector envs: a seed re-seeds the vector env's own np_random.
            super().reset(seed=int(seed))
        if seed is None and not self._seeded:
            # A first unseeded reset draws its seed from np_random (OS entropy), as
            # Gymnasium's do.
            seed = int(self.np_random.integers(0, SEED_LIMIT))
        if seed is None:
            seeds = [None] * self.num_envs
        elif isinstance(seed, (int, np.integer)):
            seeds = [int(seed) + i for i in range(self.num_envs)]
        else:
            seeds = [None if s is None else int(s) for s in seed]
            if len(seeds) != self.num_envs:
                raise ValueError(f"{len(seeds)} seeds for num_envs={self.num_envs}: pass one per sub-env")
        if any(s is not None and s < 0 for s in seeds):
            raise ValueError(f"seeds must be non-negative, got {seed}")
        if any(s is not None for s in seeds):
            self._seeded = True
        obs, infos = self._env.reset(seeds)
        return self._obs(obs), infos

    def step(self, actions):
        """Step every sub-env (in Rust, on all cores) and autoreset the finished ones.

        Args:
            actions: ``num_envs × act_dim`` actions.

        Returns:
            tuple: ``(obs, rewards, terminated, truncated, infos)``, arrays over the
            sub-envs; the autoreset mode decides where a finished episode's last
            observation appears (``infos["final_obs"]`` for same-step).

        Raises:
            ValueError: the actions are not of shape ``(num_envs, act_dim)`` (nothing is
                flattened or broadcast) or have a non-finite value.
            praxis.PraxisError: the vector env is closed.
        """
        a = np.ascontiguousarray(actions, dtype=np.float64)
        if a.shape != self.action_space.shape:
            raise ValueError(f"actions have shape {a.shape}, expected {self.action_space.shape} (num_envs, act_dim)")
        obs, rewards, terminated, truncated, infos = self._env.step(a)
        if self._layout is not None and "final_obs" in infos:
            infos["final_obs"] = np.array(
                [None if o is None else split(self._layout, o, dtype=self.dtype) for o in infos["final_obs"]],
                dtype=object,
            )
        elif self.dtype != np.float64 and "final_obs" in infos:
            infos["final_obs"] = np.array(
                [None if o is None else o.astype(self.dtype) for o in infos["final_obs"]], dtype=object
            )
        if self._copy:
            return self._obs(obs), rewards.copy(), terminated.copy(), truncated.copy(), infos
        return self._obs(obs), rewards, terminated, truncated, infos

    def _obs(self, flat: np.ndarray):
        if self._layout is None:
            if self.dtype == np.float64:
                return flat.copy() if self._copy else flat
            if self._copy:
                return flat.astype(self.dtype)
            np.copyto(self._flat_obs, flat, casting="same_kind")
            return self._flat_obs
        return split(self._layout, flat, None if self._copy else self._dict_obs, self.dtype)

    def compute_reward(self, achieved_goal, desired_goal, info=None) -> np.ndarray:
        """The sub-envs' reward for goal pairs of shape ``(…, 3)`` (``float32``)."""
        return goal_call(self._env, "compute_reward", achieved_goal, desired_goal, np.float32)

    def compute_terminated(self, achieved_goal, desired_goal, info=None) -> np.ndarray:
        """Whether each goal pair ends an episode."""
        return goal_call(self._env, "compute_terminated", achieved_goal, desired_goal, bool)

    def render(self) -> tuple:
        """Each sub-env's current frame (``H × W × 3`` uint8; ``None`` without a render
        mode), as ``SyncVectorEnv.render``."""
        return tuple(self._env.render())

    def close_extras(self, **kwargs: Any) -> None:
        """Release the native env (``close()`` calls it)."""
        self._env.close()


class _VectorEntryPoint:
    """``gymnasium.make_vec``'s constructor for one id: a module-level class, so that an
    env's spec (which holds it) pickles."""

    def __init__(self, env_id: str) -> None:
        self.env_id = env_id

    def __call__(self, num_envs: int = 1, **kwargs: Any) -> PraxisVectorEnv:
        return PraxisVectorEnv(self.env_id, num_envs=num_envs, **kwargs)

    def __repr__(self) -> str:
        return f"praxis.vector_entry_point({self.env_id!r})"


def vector_entry_point(env_id: str) -> _VectorEntryPoint:
    """The ``vector_entry_point`` Gymnasium registers for ``praxis/<env_id>``."""
    return _VectorEntryPoint(env_id)
