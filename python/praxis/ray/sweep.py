"""A grid sweep of a praxis learner on Ray Tune, with ASHA early stopping, ending in a
table and a figure in its run folder."""

from __future__ import annotations

import csv
import json
import math
import os
import statistics
import time
from pathlib import Path
from typing import Optional, Sequence, Union

import ray
from ray import tune
from ray.tune.schedulers import ASHAScheduler

from .. import _praxis
from ..training import LEARNERS, default_config
from .trainable import TRAINABLE_KEYS, trainable

#: The example sweep: PPO trial 75 (thesis Table 3.2) over learning rates × schedules ×
#: seeds (the thesis's future work: "different learning rates and schedules").
EXAMPLE_GRID = {
    "learning_rate": [1e-4, 3e-4, 1e-3],
    "lr_schedule": ["constant", "linear", "cosine"],
    "seed": [0, 1],
}

#: The progress counter ASHA measures each learner's trials by.
TIME_ATTR = {
    "ppo": "timesteps",
    "sac": "timesteps",
    "td3": "timesteps",
    "tqc": "timesteps",
    "ik": "epoch",
    "blackbox": "generation",
    "pitch": "training_iteration",
    "benchmark": "training_iteration",
}


def _max_t(learner: str, preset: Optional[str], fixed: dict) -> int:
    base = dict(default_config(learner, preset), **fixed)
    if learner in ("ppo", "sac", "td3", "tqc"):
        return int(base["total_timesteps"])
    if learner == "ik":
        return int(base["epochs"])
    if learner == "blackbox":
        return int(base["episodes"])
    return 100


def _toml_value(v) -> str:
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, float) and not math.isfinite(v):
        return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf")
    return repr(v)


def _final_metric(metrics: dict) -> float:
    for key in ("eval_success_rate", "success_rate"):
        v = metrics.get(key)
        if isinstance(v, (int, float)) and math.isfinite(v):
            return float(v)
    return float("nan")


def sweep(
    out: Union[str, os.PathLike],
    *,
    learner: str = "ppo",
    preset: Optional[str] = "75",
    grid: Optional[dict] = None,
    fixed: Optional[dict] = None,
    metric: str = "success_rate",
    asha: bool = True,
    grace: Optional[int] = None,
    max_t: Optional[int] = None,
    cpus_per_trial: int = 1,
    max_failures: int = 3,
    eval_episodes: int = 100,
    verbose: int = 1,
) -> list:
    """Run every combination of ``grid`` (key → values of the learner's config) over
    ``fixed`` as Tune trials of :func:`trainable`, on the Ray that is running (or a local one
    started here), and write into ``out``:

    * ``config.txt`` — the sweep's settings;
    * ``tune/`` — Tune's storage: trials, their metrics and checkpoints. Called again on the
      same ``out``, the sweep restores it: finished trials are kept, unfinished ones continue
      from their last checkpoint;
    * ``results.csv`` — one row per trial: its grid values, the progress it reached, whether
      ASHA stopped it, its last training figures and (PPO) its deterministic evaluation;
    * ``summary.md`` — the table and the best configuration;
    * ``success_vs_config.svg`` — the final success rate (mean ± standard deviation over the
      grid's last key, e.g. seeds) against the first key, one line per value of the second.

    ASHA (``asha=True``) stops trials whose ``metric`` trails at its rungs, measured in the
    learner's progress counter (PPO: timesteps) from ``grace`` (default ``max_t / 10``) by
    factors of 3 below ``max_t``; a trial that passes them all runs to its end and is
    evaluated. A trial whose worker or node dies is restarted up to ``max_failures`` times
    from its last checkpoint.
    Returns the rows of ``results.csv``."""
    if learner not in LEARNERS:
        raise ValueError(f"learner: unknown {learner!r} (one of {', '.join(LEARNERS)})")
    if learner not in ("ppo", "sac", "td3", "tqc"):
        preset = None
    grid = dict(EXAMPLE_GRID if grid is None and learner == "ppo" else (grid or {}))
    fixed = dict(fixed or {})
    if not grid:
        raise ValueError("grid: needs at least one key with values")
    for key, values in grid.items():
        if not isinstance(values, (list, tuple)) or not values:
            raise ValueError(f"grid: {key!r} needs a non-empty list of values")
    known = set(default_config(learner, preset)) | set(TRAINABLE_KEYS)
    known |= {"data", "robot"} if learner == "ik" else {"target_kl"} if learner == "ppo" else set()
    for key in list(grid) + list(fixed):
        if key not in known:
            raise ValueError(f"unknown key {key!r} for learner {learner} (known: {', '.join(sorted(known))})")
    out = Path(out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    time_attr = TIME_ATTR[learner]
    max_t = int(max_t or _max_t(learner, preset, fixed))
    # Rungs at grace · 3^k below the budget (max_t / 10: 10 %, 30 %, 90 %), none at the
    # budget itself, so that a trial which passes them all runs to its end and reports its
    # evaluation; ASHA stops nothing at max_t (stop_last_trials=False).
    grace = int(grace or max(1, max_t // 10))
    settings = {
        "learner": learner,
        "preset": preset or "",
        "metric": metric,
        "asha": asha,
        "time_attr": time_attr,
        "grace": grace,
        "max_t": max_t,
        "cpus_per_trial": cpus_per_trial,
        "max_failures": max_failures,
        "eval_episodes": eval_episodes,
    }
    lines = [f"{k} = {_toml_value(v)}" for k, v in settings.items()]
    lines += ["", "[grid]"] + [f"{k} = {_toml_value(v)}" for k, v in grid.items()]
    lines += ["", "[fixed]"] + [f"{k} = {_toml_value(v)}" for k, v in fixed.items()]
    tmp = out / "config.txt.partial"
    tmp.write_text("\n".join(lines) + "\n")
    tmp.replace(out / "config.txt")

    if not ray.is_initialized():
        ray.init(address=os.environ.get("RAY_ADDRESS") or None)
    param_space = dict(fixed, learner=learner, eval_episodes=eval_episodes)
    if preset:
        param_space["preset"] = preset
    for key, values in grid.items():
        param_space[key] = tune.grid_search(list(values))
    resources = tune.with_resources(trainable, {"cpu": cpus_per_trial})
    storage = out / "tune"
    name = "trials"
    scheduler = (
        ASHAScheduler(
            time_attr=time_attr,
            max_t=max_t,
            grace_period=grace,
            reduction_factor=3,
            stop_last_trials=False,
        )
        if asha
        else None
    )
    if tune.Tuner.can_restore(storage / name):
        tuner = tune.Tuner.restore(
            str(storage / name),
            resources,
            resume_unfinished=True,
            resume_errored=True,
            param_space=param_space,
        )
    else:
        tuner = tune.Tuner(
            resources,
            param_space=param_space,
            tune_config=tune.TuneConfig(metric=metric, mode="max", scheduler=scheduler),
            run_config=tune.RunConfig(
                name=name,
                storage_path=str(storage),
                failure_config=tune.FailureConfig(max_failures=max_failures),
                checkpoint_config=tune.CheckpointConfig(num_to_keep=2),
                verbose=verbose,
            ),
        )
    started = time.time()
    results = tuner.fit()
    rows = []
    keys = list(grid)
    for r in results:
        m = r.metrics or {}
        cfg = r.config or {}
        row = {k: cfg.get(k) for k in keys}
        row.update(
            {
                time_attr: m.get(time_attr, m.get("training_iteration")),
                "finished": bool(m.get("finished", False)),
                "resumed": bool(m.get("resumed", False)),
                "error": "" if r.error is None else type(r.error).__name__,
                metric: m.get(metric),
                "final_success": _final_metric(m),
            }
        )
        for k in ("eval_success_rate", "eval_mean_distance", "mean_final_distance"):
            if k in m:
                row[k] = m[k]
        row["trial_dir"] = r.path
        rows.append(row)
    rows.sort(key=lambda r: [str(r[k]) for k in keys])
    _write_outputs(out, rows, keys, metric, time_attr, learner, preset, time.time() - started)
    return rows


def _write_outputs(
    out: Path, rows: list, keys: Sequence[str], metric: str, time_attr: str, learner: str, preset, seconds: float
) -> None:
    columns: list = []
    for r in rows:
        for k in r:
            if k not in columns:
                columns.append(k)
    tmp = out / "results.csv.partial"
    with tmp.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns)
        w.writeheader()
        for r in rows:
            w.writerow(r)
    tmp.replace(out / "results.csv")

    def fmt(v) -> str:
        if isinstance(v, float):
            return f"{v:.4g}"
        return "" if v is None else str(v)

    shown = [c for c in columns if c != "trial_dir"]
    md = [f"# Sweep: {learner}{' ' + preset if preset else ''} on Ray Tune", ""]
    md.append(
        f"{len(rows)} trials, {sum(r['finished'] for r in rows)} run to the end "
        f"(the others stopped by ASHA or failed); this call took {seconds:.0f} s."
    )
    md += ["", "| " + " | ".join(shown) + " |", "|" + "---|" * len(shown)]
    md += ["| " + " | ".join(fmt(r.get(c)) for c in shown) + " |" for r in rows]
    best = max(rows, key=lambda r: r["final_success"] if math.isfinite(r["final_success"]) else -1.0, default=None)
    if best is not None:
        md += [
            "",
            "Best: " + ", ".join(f"{k} = {best[k]}" for k in keys) + f" (final success {fmt(best['final_success'])}).",
        ]
    tmp = out / "summary.md.partial"
    tmp.write_text("\n".join(md) + "\n")
    tmp.replace(out / "summary.md")

    # Success against the first key, a line per value of the second, mean ± sd over the rest.
    x_key = keys[0]
    line_key = keys[1] if len(keys) >= 2 else None
    try:
        xs = [float(r[x_key]) for r in rows]
    except (TypeError, ValueError):
        xs = None
    log_x = bool(xs) and min(xs) > 0 and max(xs) / min(xs) >= 10
    groups: dict = {}
    for r in rows:
        label = f"{line_key} = {r[line_key]}" if line_key else metric
        if xs is None:
            x = float(sorted({str(q[x_key]) for q in rows}).index(str(r[x_key])))
        else:
            x = math.log10(float(r[x_key])) if log_x else float(r[x_key])
        groups.setdefault(label, {}).setdefault(x, []).append(r["final_success"])
    series = []
    for label, by_x in groups.items():
        pts = []
        for x in sorted(by_x):
            v = [s for s in by_x[x] if math.isfinite(s)]
            if v:
                pts.append((x, statistics.fmean(v), statistics.pstdev(v) if len(v) > 1 else 0.0))
        series.append((label, pts))
    _praxis.error_bar_plot(
        os.fspath(out / "success_vs_config.svg"),
        f"{learner}{' ' + preset if preset else ''}: final success by configuration",
        f"log10 {x_key}" if log_x else x_key,
        "final success rate",
        series,
        False,
    )
