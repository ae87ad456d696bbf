"""Robot models on NumPy: joint tables, batched FK, Jacobians, IK and collision checks.

Every batched call takes one joint vector (``dof`` values) or a batch (``n × dof``) and
answers in the same shape; batches run in Rust on all cores with the GIL released.
"""

from __future__ import annotations

import os
from typing import Optional, Sequence, Tuple, Union

import numpy as np

from . import _praxis

ArrayLike = Union[np.ndarray, Sequence[float], Sequence[Sequence[float]]]


def _rows(x: ArrayLike, what: str) -> Tuple[np.ndarray, bool]:
    a = np.ascontiguousarray(x, dtype=np.float64)
    if a.ndim == 1:
        return a.reshape(1, -1), True
    if a.ndim != 2:
        raise ValueError(f"{what} must be one vector or an n × k batch, got shape {a.shape}")
    return a, False


def batched(fn, x: ArrayLike, what: str):
    """``fn`` over the rows of ``x`` (one vector or an ``n × k`` batch), answered in the
    same shape: a batch for a batch, one result for one vector."""
    rows, single = _rows(x, what)
    out = fn(rows)
    return out[0] if single else out


class Robot:
    """A robot model: ``Robot.panda()``, ``Robot.load("pitcher")``, ``Robot.from_urdf(path)``.

    Joint vectors have one value per actuated joint, in :attr:`joint_names` order (the
    order ``praxis robot show`` prints).
    """

    def __init__(self, native: "_praxis.Robot") -> None:
        self._robot = native

    @classmethod
    def panda(cls) -> "Robot":
        """The bundled Franka Panda (7 arm joints, 2 fingers)."""
        return cls(_praxis.Robot.panda())

    @classmethod
    def load(cls, spec: str) -> "Robot":
        """A bundled robot by name (``panda``, ``pitcher``) or a URDF file."""
        return cls(_praxis.Robot.load(str(spec)))

    @classmethod
    def from_urdf(cls, path: Union[str, os.PathLike]) -> "Robot":
        """A robot from a URDF file; faults raise :class:`praxis.UrdfError` naming file,
        line and element."""
        return cls(_praxis.Robot.from_urdf(os.fspath(path)))

    @property
    def name(self) -> str:
        return self._robot.name

    @property
    def dof(self) -> int:
        """Number of actuated joints."""
        return self._robot.dof

    @property
    def joint_names(self) -> list:
        return list(self._robot.joint_names)

    @property
    def aliases(self) -> list:
        """The thesis's joint names (``SHOULDER``, ``ELBOW``, …), ``None`` where a joint has none."""
        return list(self._robot.aliases)

    @property
    def link_names(self) -> list:
        return list(self._robot.link_names)

    @property
    def end_effector(self) -> str:
        return self._robot.end_effector

    @property
    def rest_pose(self) -> np.ndarray:
        return self._robot.rest_pose

    @property
    def limits(self) -> np.ndarray:
        """``dof × 4``: lower, upper, velocity, effort (NaN where a joint has none)."""
        return self._robot.limits

    @property
    def lower(self) -> np.ndarray:
        return self.limits[:, 0].copy()

    @property
    def upper(self) -> np.ndarray:
        return self.limits[:, 1].copy()

    def dof_mask(self, names: Union[str, Sequence[str]]) -> np.ndarray:
        """The joints named (URDF names or aliases; ``"SHOULDER,ELBOW"`` or a list) as a
        boolean mask over :attr:`joint_names`."""
        return self._robot.dof_mask(_names(names))

    def expand(self, q: ArrayLike, dof: Union[str, Sequence[str]]) -> np.ndarray:
        """Full joint vectors from values of the joints ``dof``; the others at the rest pose."""
        return batched(lambda rows: self._robot.expand(rows, _names(dof)), q, "q")

    def fk(self, q: ArrayLike, link: Optional[str] = None, pose: bool = False) -> np.ndarray:
        """Positions (``… × 3``) of ``link`` (default the end effector), or poses
        (``… × 7``: x, y, z, qx, qy, qz, qw) with ``pose=True``."""
        return batched(lambda rows: self._robot.fk(rows, link, pose), q, "q")

    def jacobian(self, q: ArrayLike, link: Optional[str] = None) -> np.ndarray:
        """Geometric Jacobians (``… × 6 × dof``: linear then angular rows, world frame)."""
        return batched(lambda rows: self._robot.jacobian(rows, link), q, "q")

    def ik(
        self,
        targets: ArrayLike,
        *,
        link: Optional[str] = None,
        dof: Optional[Union[str, Sequence[str]]] = None,
        seed: int = 0,
        restarts: int = 50,
        tolerance: float = 1e-4,
    ) -> Tuple[np.ndarray, np.ndarray]:
        """Position IK for targets (``… × 3``): ``(q, converged)``. Target ``i`` uses
        seed ``seed + i`` (target 0 answers as ``praxis robot ik --seed SEED``)."""
        rows, single = _rows(targets, "targets")
        q, ok = self._robot.ik(
            rows, link, None if dof is None else _names(dof), int(seed), int(restarts), float(tolerance)
        )
        return (q[0], bool(ok[0])) if single else (q, ok)

    def check_collision(self, q: ArrayLike):
        """Whether each pose collides with itself or the floor (a bool, or a bool array)."""
        out = batched(self._robot.check_collision, q, "q")
        return bool(out) if np.ndim(out) == 0 else out

    def contacts(self, q: ArrayLike) -> list:
        """The contacts of one pose, described as ``praxis robot check`` prints them."""
        return list(self._robot.contacts(np.asarray(q, dtype=np.float64).tolist()))

    def __repr__(self) -> str:
        return f"Robot({self.name!r}, dof={self.dof})"


def _names(names: Union[str, Sequence[str]]) -> list:
    if isinstance(names, str):
        return [n.strip() for n in names.split(",") if n.strip()]
    return [str(n) for n in names]
