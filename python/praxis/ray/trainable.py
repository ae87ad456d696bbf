"""The Tune function trainable: one praxis run per trial, its run folder the Tune
checkpoint."""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path
from typing import Optional

from ray import tune

from ..training import LEARNERS, evaluate_policy, train

#: The off-policy learners (their config has an ``eval_episodes`` of its own).
OFF_POLICY = ("sac", "td3", "tqc")

#: Keys of a trial's config that are the trainable's, not the learner's.
TRAINABLE_KEYS = ("learner", "preset", "eval_episodes", "eval_seed", "threads")


def checkpoint_step(run: Path) -> Optional[int]:
    """The step of the run folder's praxis checkpoint (``checkpoint/manifest.txt``), or
    ``None`` when it has none yet."""
    for name in ("checkpoint", "checkpoint.new"):
        manifest = run / name / "manifest.txt"
        try:
            first = manifest.read_text().splitlines()[0]
        except (OSError, IndexError):
            continue
        key, _, value = first.partition("=")
        if key.strip() == "step":
            try:
                return int(value)
            except ValueError:
                return None
    return None


def _report(metrics: dict, run: Path, with_checkpoint: bool) -> None:
    if not with_checkpoint:
        tune.report(metrics)
        return
    # A copy of the whole run folder (config, records, checkpoint/): Tune persists it to
    # the run's storage before `report` returns, and the praxis loop waits meanwhile.
    with tempfile.TemporaryDirectory(prefix="praxis-ckpt-") as tmp:
        shutil.copytree(run, Path(tmp) / "run")
        tune.report(metrics, checkpoint=tune.Checkpoint.from_directory(tmp))


def trainable(config: dict) -> None:
    """Run one praxis learner as a Tune trial.

    ``config`` holds ``learner`` (default ``ppo``; ``sac``, ``td3`` and ``tqc`` too),
    optionally ``preset`` (e.g. PPO's ``75``, TQC's ``reach``), ``eval_episodes`` /
    ``eval_seed`` (PPO and the off-policy learners: the deterministic evaluation at the
    end, as ``praxis rl eval``; default 100 episodes from seed 1 000 000; an off-policy
    learner's own per-round evaluation takes the ``eval_episodes`` given too), ``threads``
    (rayon threads of this trial, default its CPUs), and any key of the learner's
    ``config.txt``. The run folder is ``run/`` in the trial's folder; each new praxis
    checkpoint is reported as a Tune checkpoint (a copy of the folder) and a restarted
    trial continues from the latest one, ending with the uninterrupted run's result."""
    cfg = dict(config)
    learner = cfg.pop("learner", "ppo")
    if learner not in LEARNERS:
        raise ValueError(f"learner: unknown {learner!r} (one of {', '.join(LEARNERS)})")
    preset = cfg.pop("preset", None)
    if learner in OFF_POLICY and "eval_episodes" in cfg:
        cfg["eval_episodes"] = int(cfg["eval_episodes"])
        eval_episodes = cfg["eval_episodes"]
    else:
        eval_episodes = int(cfg.pop("eval_episodes", 100))
    eval_seed = int(cfg.pop("eval_seed", 1_000_000))
    threads = cfg.pop("threads", None)
    if threads is None:
        cpus = tune.get_context().get_trial_resources().required_resources.get("CPU", 1)
        threads = max(1, int(cpus))
    # Read by rayon when praxis first runs in parallel in this worker process.
    os.environ.setdefault("RAYON_NUM_THREADS", str(int(threads)))

    run = Path(tune.get_context().get_trial_dir()) / "run"
    shutil.rmtree(run, ignore_errors=True)
    resume = False
    checkpoint = tune.get_checkpoint()
    if checkpoint is not None:
        with checkpoint.as_directory() as d:
            shutil.copytree(Path(d) / "run", run)
        resume = True
    last = [checkpoint_step(run)]
    every_call = learner == "benchmark"  # its state is results.csv, one row per cell

    def on_progress(metrics: dict) -> None:
        step = checkpoint_step(run)
        fresh = step is not None and step != last[0]
        if fresh:
            last[0] = step
        _report(dict(metrics, resumed=resume), run, fresh or every_call)

    final = train(learner, cfg, run, resume=resume, on_progress=on_progress, preset=preset)
    metrics = dict(final or {}, resumed=resume, finished=True)
    if (learner == "ppo" or learner in OFF_POLICY) and eval_episodes > 0:
        ev = evaluate_policy(run, eval_episodes, eval_seed)
        metrics.update({f"eval_{k}": v for k, v in ev.items()})
    _report(metrics, run, True)
