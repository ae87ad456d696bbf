"""Trained models from their run folders: IK controllers and PPO policies on NumPy."""

from __future__ import annotations

import errno
import os
from typing import Union

import gymnasium as gym
import numpy as np

from . import _praxis
from .robot import batched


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


def _existing(path: Union[str, os.PathLike]) -> str:
    """``path`` as a string; a missing one is ``FileNotFoundError`` naming it."""
    p = os.fspath(path)
    if not os.path.exists(p):
        raise FileNotFoundError(errno.ENOENT, "no such file or folder", p)
    return p


def load_ik_controller(path: Union[str, os.PathLike]) -> IkController:
    """Load a trained IK controller.

    Args:
        path: its run folder (``praxis ik train`` / ``blackbox train``) or the run's ``model/``.

    Returns:
        The controller; ``solve(targets)`` gives full joint vectors.

    Raises:
        FileNotFoundError: ``path`` does not exist.
        PraxisError: it is not a trained model's folder (the message says why).
    """
    return IkController(_praxis.IkController.load(_existing(path)))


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
    """Load a trained PPO policy.

    Args:
        path: its run folder (``praxis rl train``), or the run's ``policy/`` or ``checkpoint/``.

    Returns:
        The policy; ``act(obs)`` gives its deterministic actions.

    Raises:
        FileNotFoundError: ``path`` does not exist.
        PraxisError: it is not a policy folder (the message says why).

    Example:
        >>> policy = praxis.load_policy("runs/ppo-73")
        >>> env = policy.make_env()
    """
    return Policy(_praxis.Policy.load(_existing(path)))
