"""IK datasets from Python: the CLI's generator, writing the same HDF5 files."""

from __future__ import annotations

import os
from typing import Optional, Sequence, Union

from . import _praxis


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
    """Write an IK dataset to ``path`` as ``praxis dataset generate`` does.

    The file is HDF5 in the CLI's layout, byte-identical to it for the same arguments:
    ``cartesian`` (n × 3), ``joints`` (n × dof) and, with ``energy=True``, ``energy`` (n,).

    Args:
        path: the file to write; an existing one is refused unless ``overwrite=True``.
        samples: joint vectors drawn (those that collide are pruned).
        dof: the enabled joints (names or aliases, a list or ``"A,B"``); ``None``: all.
        robot: a bundled robot or a URDF file.
        seed: the seed of every draw (the same file for any ``workers``).
        workers, chunk: threads and samples per chunk (``None``: praxis's defaults).
        energy: also simulate the move from rest to each pose and store its energy.
        overwrite: replace an existing file.

    Returns:
        The generator's report (samples drawn and kept, pruned counts, seconds).

    Example:
        >>> praxis.generate_dataset("ik.h5", 200_000, dof=["SHOULDER", "ELBOW"])
    """
    names = [n.strip() for n in dof.split(",")] if isinstance(dof, str) else None if dof is None else list(dof)
    return _praxis.generate_dataset(
        os.fspath(path), int(samples), names, robot, int(seed), workers, chunk, bool(energy), bool(overwrite)
    )
