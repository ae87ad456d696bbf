"""praxis from Python.

``import praxis`` registers every praxis environment with Gymnasium under the ``praxis/``
namespace::

    import gymnasium as gym
    import praxis

    env = gym.make("praxis/PandaReach-v0", render_mode="rgb_array")
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

    envs = gym.make_vec("praxis/PandaReach-v0", num_envs=16,
                        vectorization_mode="vector_entry_point")   # steps in Rust

    robot = praxis.Robot.panda()
    robot.fk(robot.rest_pose)                  # end-effector position

Also here: :class:`Robot` (FK, Jacobians, IK, collision checks on NumPy),
:func:`generate_dataset` (the CLI's HDF5 datasets), :func:`load_ik_controller` and
:func:`load_policy` (trained models from their run folders), and ``praxis.sb3`` (a
Stable-Baselines3 ``VecEnv``), :func:`train` (every learner's Rust training loop with a
progress callback and resume) and ``praxis.ray`` (Ray Tune sweeps, distributed evolution
strategies). Errors: bad arguments raise ``ValueError`` (a bad URDF
:class:`UrdfError`, a subclass), anything else :class:`PraxisError`.
"""

from __future__ import annotations

import os
from typing import Optional, Sequence, Union

import gymnasium as gym
import numpy as np

from . import _praxis
from ._praxis import PraxisError, UrdfError
from .env import ENV_CLASSES, PraxisEnv
from .robot import Robot, batched
from .training import default_config, evaluate_policy, train
from .vector import PraxisVectorEnv, vector_entry_point

__version__ = _praxis.__version__

__all__ = [
    "PraxisEnv",
    "PraxisError",
    "PraxisVectorEnv",
    "Robot",
    "UrdfError",
    "default_config",
    "env_ids",
    "evaluate_policy",
    "generate_dataset",
    "load_ik_controller",
    "load_policy",
    "train",
]


def env_ids() -> list:
    """The Gymnasium ids praxis registers (``praxis/PandaReach-v0``, …)."""
    return [f"praxis/{i}" for i in ENV_CLASSES]


def _register() -> None:
    for env_id, _, max_steps in _praxis.registry():
        gid = f"praxis/{env_id}"
        if gid in gym.registry:
            continue
        gym.register(
            id=gid,
            entry_point=f"praxis.env:{ENV_CLASSES[env_id].__name__}",
            vector_entry_point=vector_entry_point(env_id),
            max_episode_steps=max_steps,
        )


_register()


def generate_dataset(
    path: Union[str, os.PathLike],
    samples: int = 1_000_000,
    *,
    dof: Optional[Union[str, Sequence[str]]] = ("SHOULDER", "ELBOW"),
    robot: str = "panda",
    seed: int = 0,
    workers: Optional[int] = None,
    chunk: Optional[int] = None,
    energy: bool = False,
    overwrite: bool = False,
) -> dict:
    """Write an IK dataset to ``path`` (HDF5, the layout ``praxis dataset generate`` writes,
    byte-identical to it for the same arguments): ``cartesian`` (n × 3), ``joints``
    (n × dof), with ``energy=True`` also ``energy`` (n,). Refuses to replace an existing
    file unless ``overwrite=True``. Returns the generator's report."""
    names = [n.strip() for n in dof.split(",")] if isinstance(dof, str) else None if dof is None else list(dof)
    return _praxis.generate_dataset(
        os.fspath(path), int(samples), names, robot, int(seed), workers, chunk, bool(energy), bool(overwrite)
    )


class IkController:
    """A trained IK network (``praxis ik train`` / ``praxis blackbox train``)."""

    def __init__(self, native: "_praxis.IkController") -> None:
        self._c = native

    @property
    def dof_names(self) -> list:
        return list(self._c.dof_names)

    @property
    def robot(self) -> str:
        return self._c.robot

    def solve(self, targets) -> np.ndarray:
        """Full joint vectors for targets (``… × 3``)."""
        return batched(self._c.solve, targets, "targets")


def load_ik_controller(path: Union[str, os.PathLike]) -> IkController:
    """Load a trained IK controller from its run folder (or the run's ``model/``)."""
    return IkController(_praxis.IkController.load(os.fspath(path)))


class Policy:
    """A trained PPO policy (``praxis rl train``): deterministic actions on NumPy."""

    def __init__(self, native: "_praxis.Policy") -> None:
        self._p = native

    @property
    def env_id(self) -> str:
        """The Gymnasium id of the env it was trained on."""
        return f"praxis/{self._p.env_id}"

    @property
    def env_config(self) -> dict:
        """The env's config keys from the run's ``config.txt`` (as text)."""
        return dict(self._p.env_config)

    def make_env(self, **kwargs):
        """``gymnasium.make`` of the env it was trained on, with the run's config."""
        return gym.make(self.env_id, **{**self.env_config, **kwargs})

    def act(self, obs) -> np.ndarray:
        """The mean actions (clipped to the env's action space, as ``praxis rl eval``) for
        observations (``… × obs_dim``)."""
        return batched(self._p.act, obs, "obs")


def load_policy(path: Union[str, os.PathLike]) -> Policy:
    """Load a trained PPO policy from its run folder (or its ``policy/`` or ``checkpoint/``)."""
    return Policy(_praxis.Policy.load(os.fspath(path)))
