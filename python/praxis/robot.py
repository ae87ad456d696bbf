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
        """The bundled Franka Panda (7 arm joints, 2 fingers).

        Returns:
            Robot: the model ``praxis robot show panda`` prints.
        """
        return cls(_praxis.Robot.panda())

    @classmethod
    def load(cls, spec: str) -> "Robot":
        """A bundled robot by name or a robot from a URDF file.

        Args:
            spec: ``"panda"``, ``"pitcher"``, or a path to a ``.urdf`` file; ``package://``
                meshes resolve against the file's folder, the folders above it and
                ``PRAXIS_PACKAGE_PATH`` (read at each call).

        Returns:
            Robot: the loaded model.

        Raises:
            FileNotFoundError: ``spec`` names no bundled robot and no file.
            praxis.UrdfError: the URDF is malformed (file, line and element named).

        Example:
            >>> Robot.load("pitcher").dof
            3
        """
        return cls(_praxis.Robot.load(str(spec)))

    @classmethod
    def from_urdf(cls, path: Union[str, os.PathLike]) -> "Robot":
        """A robot from a URDF file.

        Args:
            path: the ``.urdf`` file; meshes resolve as in :meth:`load`.

        Returns:
            Robot: the loaded model.

        Raises:
            FileNotFoundError: no file at ``path``.
            praxis.UrdfError: the file is malformed (file, line and element named).
        """
        return cls(_praxis.Robot.from_urdf(os.fspath(path)))

    @property
    def name(self) -> str:
        """The robot's name (the URDF's ``<robot name>``)."""
        return self._robot.name

    @property
    def dof(self) -> int:
        """Number of actuated joints."""
        return self._robot.dof

    @property
    def joint_names(self) -> list:
        """The actuated joints' URDF names, in joint-vector order."""
        return list(self._robot.joint_names)

    @property
    def aliases(self) -> list:
        """The thesis's joint names (``SHOULDER``, ``ELBOW``, …), ``None`` where a joint has none."""
        return list(self._robot.aliases)

    @property
    def link_names(self) -> list:
        """Every link's name, parents first."""
        return list(self._robot.link_names)

    @property
    def end_effector(self) -> str:
        """The link :meth:`fk` and :meth:`ik` use when no ``link`` is given."""
        return self._robot.end_effector

    @property
    def rest_pose(self) -> np.ndarray:
        """The rest pose (``dof`` values): where disabled joints are held."""
        return self._robot.rest_pose

    @property
    def limits(self) -> np.ndarray:
        """``dof × 4``: lower, upper, velocity, effort (NaN where a joint has none)."""
        return self._robot.limits

    @property
    def lower(self) -> np.ndarray:
        """Lower joint limits (``dof`` values, NaN where a joint has none)."""
        return self.limits[:, 0].copy()

    @property
    def upper(self) -> np.ndarray:
        """Upper joint limits (``dof`` values, NaN where a joint has none)."""
        return self.limits[:, 1].copy()

    def dof_mask(self, names: Union[str, Sequence[str]]) -> np.ndarray:
        """The joints named, as a boolean mask over :attr:`joint_names`.

        Args:
            names: URDF names or aliases, comma-separated (``"SHOULDER,ELBOW"``) or a list.

        Returns:
            np.ndarray: ``dof`` booleans.

        Raises:
            ValueError: a name is no joint of this robot (it is named).
        """
        return self._robot.dof_mask(_names(names))

    def expand(self, q: ArrayLike, dof: Union[str, Sequence[str]]) -> np.ndarray:
        """Full joint vectors from values of some joints, the others at the rest pose.

        Args:
            q: values of the joints ``dof`` (one vector or an ``n × len(dof)`` batch).
            dof: the joints ``q`` holds, as for :meth:`dof_mask`.

        Returns:
            np.ndarray: ``dof``-long vectors, in the shape of ``q``.

        Raises:
            ValueError: a bad joint name, or ``q``'s width is not ``len(dof)``.
        """
        return batched(lambda rows: self._robot.expand(rows, _names(dof)), q, "q")

    def fk(self, q: ArrayLike, link: Optional[str] = None, pose: bool = False) -> np.ndarray:
        """Forward kinematics.

        Args:
            q: joint vectors (``dof`` values, or an ``n × dof`` batch).
            link: the link (default :attr:`end_effector`).
            pose: answer poses instead of positions.

        Returns:
            np.ndarray: positions (``… × 3``, m) or poses (``… × 7``: x, y, z, qx, qy,
            qz, qw) in the robot's base frame, in the shape of ``q``.

        Raises:
            ValueError: ``q`` has the wrong width or a non-finite value; ``link`` is unknown.

        Example:
            >>> Robot.panda().fk(Robot.panda().rest_pose).shape
            (3,)
        """
        return batched(lambda rows: self._robot.fk(rows, link, pose), q, "q")

    def jacobian(self, q: ArrayLike, link: Optional[str] = None) -> np.ndarray:
        """Geometric Jacobians.

        Args:
            q: joint vectors (``dof`` values, or an ``n × dof`` batch).
            link: the link (default :attr:`end_effector`).

        Returns:
            np.ndarray: ``… × 6 × dof``, linear then angular rows, in the base frame.

        Raises:
            ValueError: as :meth:`fk`.
        """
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
        """Position IK (damped least squares with seeded random restarts).

        Args:
            targets: positions (``3`` values, or an ``n × 3`` batch, m).
            link: the link to place (default :attr:`end_effector`).
            dof: the joints the solver may move (default all); the others stay at rest.
            seed: target ``i`` uses seed ``seed + i`` (target 0 answers as
                ``praxis robot ik --seed SEED``).
            restarts: random restarts after the first try.
            tolerance: the position error (m) that counts as converged.

        Returns:
            tuple: ``(q, converged)``: joint vectors (``… × dof``) and whether each met
            ``tolerance`` (a bool, or a bool array for a batch).

        Raises:
            ValueError: a bad target shape, joint or link name.
        """
        rows, single = _rows(targets, "targets")
        q, ok = self._robot.ik(
            rows, link, None if dof is None else _names(dof), int(seed), int(restarts), float(tolerance)
        )
        return (q[0], bool(ok[0])) if single else (q, ok)

    def check_collision(self, q: ArrayLike):
        """Whether poses collide with the robot itself or the floor.

        Args:
            q: joint vectors (``dof`` values, or an ``n × dof`` batch).

        Returns:
            bool or np.ndarray: one answer per pose.

        Raises:
            ValueError: as :meth:`fk`.
        """
        out = batched(self._robot.check_collision, q, "q")
        return bool(out) if np.ndim(out) == 0 else out

    def contacts(self, q: ArrayLike) -> list:
        """The contacts of one pose.

        Args:
            q: one joint vector (``dof`` values).

        Returns:
            list[str]: each contact as ``praxis robot check`` prints it; empty when free.

        Raises:
            ValueError: as :meth:`fk`.
        """
        return list(self._robot.contacts(np.asarray(q, dtype=np.float64).tolist()))

    def __repr__(self) -> str:
        return f"Robot({self.name!r}, dof={self.dof})"


def _names(names: Union[str, Sequence[str]]) -> list:
    if isinstance(names, str):
        return [n.strip() for n in names.split(",") if n.strip()]
    return [str(n) for n in names]
