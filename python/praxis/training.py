"""praxis's training loops from Python: each learner's own Rust loop, the CLI's run folder,
a callback per update and resume from the folder's checkpoint (``praxis.ray`` builds its
Tune trainables on this)."""

from __future__ import annotations

import json
import os
from typing import Callable, Optional, Union

from . import _praxis

LEARNERS = ("ppo", "ik", "blackbox", "pitch", "benchmark")


def train(
    learner: str,
    config: Optional[dict] = None,
    out: Union[str, os.PathLike, None] = None,
    *,
    resume: bool = False,
    on_progress: Optional[Callable[[dict], None]] = None,
    preset: Optional[str] = None,
    workers=None,
) -> dict:
    """Train ``learner`` into the run folder ``out``, as the CLI does
    (``ppo``: ``praxis rl train``, ``ik``: ``ik train``, ``blackbox``: ``blackbox train``,
    ``pitch``: ``pitch train``, ``benchmark``: ``praxis benchmark``).

    ``config`` holds keys of the learner's ``config.txt`` over its defaults (for ``ppo``
    over ``preset``, e.g. ``"75"``; for ``ik`` also ``data``, the dataset's path). An unknown
    key raises ``ValueError`` naming it. ``on_progress(metrics)`` is called after every
    update, epoch, generation, stage or cell; an exception it raises stops the run after its
    checkpoint is written and propagates. ``resume=True`` continues the run in ``out`` from
    its checkpoint with the same result as an uninterrupted run. ``workers`` (black-box ES)
    evaluates the generations elsewhere (:class:`praxis.ray.es.RayEsWorkers`). Returns the
    run's final figures."""
    if learner not in LEARNERS:
        raise ValueError(f"learner: unknown {learner!r} (one of {', '.join(LEARNERS)})")
    if out is None:
        raise ValueError("out: the run folder is required")
    config = dict(config or {})
    if "data" in config:
        config["data"] = os.fspath(config["data"])
    return _praxis.train(
        learner,
        json.dumps(config),
        os.fspath(out),
        bool(resume),
        on_progress,
        preset,
        workers,
    )


def evaluate_policy(run: Union[str, os.PathLike], episodes: int = 100, seed: int = 1_000_000) -> dict:
    """Deterministic episodes of a PPO run's policy on its env, as ``praxis rl eval``."""
    return _praxis.evaluate_policy(os.fspath(run), int(episodes), int(seed))


def default_config(learner: str, preset: Optional[str] = None) -> dict:
    """The defaults of ``learner``'s config (for ``ppo``, of ``preset``): the keys
    :func:`train` takes."""
    return _praxis.default_config(learner, preset)
