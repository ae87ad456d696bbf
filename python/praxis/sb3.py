"""Stable-Baselines3 on praxis without subprocesses: a ``VecEnv`` over the native vector env.

    from stable_baselines3 import PPO
    import praxis.sb3
    venv = praxis.sb3.make_vec_env("PandaReach-v0", n_envs=4)
    PPO("MlpPolicy", venv).learn(100_000)

All sub-envs step in Rust with the GIL released. The adapter follows SB3's ``VecEnv``
contract: same-step autoreset, ``info["terminal_observation"]`` and
``info["TimeLimit.truncated"]``; ``info["is_success"]`` (where the task has success) feeds
SB3's success-rate buffer. Needs ``stable-baselines3`` (``pip install praxis[sb3]``).
"""

from __future__ import annotations

from typing import Any, Optional, Sequence

import numpy as np
from stable_baselines3.common.vec_env import VecMonitor
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

from . import _praxis
from ._config import native_settings, native_spaces, resolve_schedule, resolve_threads
from ._goal import goal_call, split
from .env import ENV_CLASSES


def _praxis_id(env_id: str) -> str:
    return env_id[len("praxis/") :] if env_id.startswith("praxis/") else env_id


class PraxisVecEnv(VecEnv):
    """``n_envs`` copies of praxis env ``env_id`` as one SB3 ``VecEnv``.

    ``max_episode_steps`` defaults to the registry's limit; ``**config`` are the env's
    config keys. Sub-env ``i`` gets seed ``seed + i`` from :meth:`seed`. With
    ``render_mode="rgb_array"`` every sub-env renders: :meth:`get_images` returns their
    frames and SB3's ``render()`` tiles them (what ``VecVideoRecorder`` records).
    ``dtype`` (``"float32"`` or ``"float64"``) is the spaces' and observations' as for
    ``gymnasium.make``: by default ``float32`` on goal-conditioned envs, ``float64``
    elsewhere (SB3 recommends ``float32`` actions; its checker warns otherwise).
    ``threads`` steps the sub-envs on a pool of that many worker threads of their own
    (``None``: rayon's global pool): under PyTorch in the same process, or another busy
    process, fewer threads than cores keeps praxis and the learner from competing for
    them (docs/python.md). ``schedule`` is the vector env's (``"adaptive"`` by default:
    each step on the worker threads or on the calling thread, whichever is faster under the
    machine's load; ``"parallel"``, ``"serial"``).
    """

    def __init__(
        self,
        env_id: str,
        n_envs: int = 1,
        max_episode_steps: Optional[int] = None,
        render_mode: Optional[str] = None,
        dtype: Any = None,
        threads: Optional[int] = None,
        schedule: str = "adaptive",
        **config: Any,
    ) -> None:
        env_id = _praxis_id(env_id)
        if env_id not in ENV_CLASSES:
            raise ValueError(f"unknown praxis env {env_id!r} (registered: {', '.join(ENV_CLASSES)})")
        meta = ENV_CLASSES[env_id].metadata
        modes = [m for m in meta["render_modes"] if m != "human"]
        settings = native_settings(env_id, modes, render_mode, config)
        limit = max_episode_steps
        if limit is None:
            limit = next(m for i, _, m, _, _ in _praxis.registry() if i == env_id)
        # The time limit of the Rust envs (none for an id without one, as Pitch-v0).
        if limit:
            settings["max_episode_steps"] = int(limit)
        self.praxis_id = env_id
        self.render_mode = render_mode
        self._venv = _praxis.VectorEnv(
            env_id, settings, int(n_envs), True, resolve_threads(threads), resolve_schedule(schedule)
        )
        self._layout = self._venv.goal_layout
        # Goal-conditioned: SB3's Dict observations (MultiInputPolicy, HerReplayBuffer).
        self.dtype, observation_space, action_space = native_spaces(env_id, self._venv, dtype)
        self._actions: Optional[np.ndarray] = None
        self._seeded = False
        super().__init__(int(n_envs), observation_space, action_space)
        # SB3's VecEnv sets the render modes; the frame rate is the env's
        # (VecVideoRecorder's video runs at it).
        self.metadata["render_fps"] = meta["render_fps"]

    def reset(self):
        seeds = list(self._seeds)
        if all(s is None for s in seeds) and not self._seeded:
            base = int(np.random.randint(0, np.iinfo(np.uint32).max, dtype=np.uint32))
            seeds = [base + i for i in range(self.num_envs)]
        if any(s is not None for s in seeds):
            self._seeded = True
        obs, _ = self._venv.reset(seeds)
        self.reset_infos = [{} for _ in range(self.num_envs)]
        self._reset_seeds()
        self._reset_options()
        return self._obs(obs)

    def _obs(self, flat: np.ndarray):
        if self._layout is None:
            return flat.astype(self.dtype)
        return split(self._layout, flat, dtype=self.dtype)

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.ascontiguousarray(actions, dtype=np.float64).reshape(self.num_envs, -1)

    def step_wait(self):
        obs, rewards, terminated, truncated, infos = self._venv.step(self._actions, per_env=True)
        for i, info in enumerate(infos):
            info["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
            if "final_obs" in info:
                info["terminal_observation"] = self._obs(info.pop("final_obs"))
        dones = np.logical_or(terminated, truncated)
        return self._obs(obs), rewards.astype(np.float32), dones, infos

    def close(self) -> None:
        self._venv.close()

    def get_images(self) -> Sequence[Optional[np.ndarray]]:
        """Each sub-env's current frame (``H × W × 3`` uint8), ``None`` without a render
        mode."""
        if self.render_mode != "rgb_array":
            return [None for _ in range(self.num_envs)]
        return self._venv.render()

    def _indices(self, indices) -> Sequence[int]:
        if indices is None:
            return range(self.num_envs)
        if isinstance(indices, int):
            return [indices]
        return indices

    def get_attr(self, attr_name: str, indices=None) -> list:
        return [getattr(self, attr_name) for _ in self._indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices=None) -> None:
        raise AttributeError(f"praxis sub-envs have no settable attribute {attr_name!r}")

    def env_method(self, method_name: str, *method_args, indices=None, **method_kwargs) -> list:
        """Only the goal-conditioned ``compute_reward(achieved_goal, desired_goal, infos)``
        (what ``HerReplayBuffer`` calls): the sub-envs are copies of one env, so one call
        serves every index."""
        if method_name == "compute_reward" and self._layout is not None:
            achieved, desired = method_args[0], method_args[1]
            rewards = goal_call(self._venv, "compute_reward", achieved, desired, np.float32)
            return [rewards for _ in self._indices(indices)]
        raise AttributeError(f"praxis sub-envs run in Rust; {method_name!r} cannot be called on them")

    def env_is_wrapped(self, wrapper_class, indices=None) -> list:
        return [False for _ in self._indices(indices)]


def make_vec_env(
    env_id: str,
    n_envs: int = 1,
    seed: Optional[int] = None,
    monitor: bool = True,
    **config: Any,
) -> VecEnv:
    """SB3's ``make_vec_env`` for praxis: a :class:`PraxisVecEnv` (in a ``VecMonitor`` that
    records episode returns and lengths, as SB3's own ``make_vec_env`` does with
    ``Monitor``), seeded ``seed + i`` when ``seed`` is given."""
    venv: VecEnv = PraxisVecEnv(env_id, n_envs, **config)
    if seed is not None:
        venv.seed(seed)
    if monitor:
        venv = VecMonitor(venv)
    return venv
