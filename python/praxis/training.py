"""praxis's training loops from Python: each learner's own Rust loop, the CLI's run folder,
a callback per update and resume from the folder's checkpoint (``praxis.ray`` builds its
Tune trainables on this)."""

from __future__ import annotations

import json
import os
from typing import Callable, Optional, Union

from . import _praxis

LEARNERS = ("ppo", "sac", "td3", "tqc", "ik", "blackbox", "pitch", "benchmark")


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
    """Train ``learner`` into the run folder ``out``, as the CLI does.

    ``ppo`` is ``praxis rl train`` (``sac``, ``td3`` and ``tqc`` are ``rl train --algo …``,
    with HER by ``{"her": True}`` on a goal-conditioned env), ``ik`` is ``ik train``, ``blackbox`` is ``blackbox
    train``, ``pitch`` is ``pitch train`` and ``benchmark`` is ``praxis benchmark``; the run
    folder is the CLI's (docs/run-folders.md).

    Args:
        learner: ``"ppo"``, ``"sac"``, ``"td3"``, ``"tqc"``, ``"ik"``, ``"blackbox"``,
            ``"pitch"`` or ``"benchmark"``.
        config: keys of the learner's ``config.txt`` over its defaults (for ``ppo``,
            ``sac``, ``td3`` and ``tqc`` over ``preset``; for ``pitch`` over the defaults of the
            pitcher it names, ``{"pitcher": "panda"}`` the Panda's; for ``ik`` also ``data``,
            the dataset's path). Resuming, over the
            run's own ``config.txt``: a key that changes it raises ``ValueError``.
        out: the run folder.
        resume: continue the run in ``out`` from its checkpoint (from its beginning if it
            stopped before the first), to the uninterrupted run's result.
        on_progress: called with the metrics of every update, epoch, generation, stage or
            cell (off-policy learners: every round of ``eval_freq`` steps); an exception it
            raises stops the run (after a checkpoint; the off-policy learners resume from
            their last one) and propagates.
        preset: a PPO preset (``"point"``, ``"73"``, ``"reach"``, …) or an off-policy one
            (``"point"``, ``"point-goal"``, ``"reach"``, ``"push"``, ``"push-cpu"``).
        workers: black-box ES only: evaluates the generations elsewhere
            (:class:`praxis.ray.es.RayEsWorkers`).

    Returns:
        The run's final figures (for ``ppo`` the last update's metrics and ``updates``;
        for ``sac``/``td3``/``tqc`` the last round's metrics and ``gradient_steps``).

    Raises:
        ValueError: an unknown learner or key, a bad value, or a setting a resume would change.
        KeyboardInterrupt: Ctrl-C; the run has written its checkpoint and can be resumed.

    Example:
        >>> praxis.train("ppo", {"total_timesteps": 20_000}, "runs/ppo", preset="point")
        >>> praxis.train("ppo", {"total_timesteps": 40_000}, "runs/ppo", resume=True)
        >>> praxis.train("tqc", {"total_timesteps": 20_000}, "runs/tqc-reach", preset="reach")
    """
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
    """Deterministic episodes of a run's policy (PPO, SAC, TD3 or TQC) on its env, as
    ``praxis rl eval``.

    Args:
        run: the run folder (or its ``policy/`` or ``checkpoint/``).
        episodes: how many episodes.
        seed: episode ``k`` resets with ``seed + k``.

    Returns:
        ``episodes``, ``success_rate``, ``mean_return`` and (PPO) ``mean_distance``,
        ``mean_energy`` or (off-policy) ``mean_length``.
    """
    return _praxis.evaluate_policy(os.fspath(run), int(episodes), int(seed))


def default_config(learner: str, preset: Optional[str] = None) -> dict:
    """The defaults of ``learner``'s config: the keys :func:`train` takes.

    Args:
        learner: as for :func:`train`.
        preset: for ``ppo``, ``sac``, ``td3`` and ``tqc``, the preset whose config to return;
            for ``pitch``, the pitcher (``"humanoid"``, the default, or ``"panda"``).

    Returns:
        The config as a dict of its ``config.txt`` keys.
    """
    return _praxis.default_config(learner, preset)
