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

import gymnasium as gym

from . import _praxis
from ._praxis import PraxisError, UrdfError
from .data import generate_dataset
from .env import ENV_CLASSES, PraxisEnv
from .models import IkController, Policy, load_ik_controller, load_policy
from .robot import Robot
from .training import default_config, evaluate_policy, train
from .vector import PraxisVectorEnv, vector_entry_point

__version__ = _praxis.__version__

__all__ = [
    "IkController",
    "Policy",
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
    for env_id, _, max_steps, _, _ in _praxis.registry():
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
