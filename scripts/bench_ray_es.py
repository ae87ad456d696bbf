"""Distributed ES scaling on this machine: the same black-box ES run in-process, on 1 Ray
actor and on N Ray actors (one CPU each), interleaved over --repeats rounds; prints
generations/s of each and the ratio to 1 actor, and checks that every run ends with the
same network. Connects to RAY_ADDRESS, or starts a local Ray with --cpus CPUs."""

from __future__ import annotations

import argparse
import filecmp
import json
import os
import statistics
import tempfile
import time
from pathlib import Path


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--episodes", type=int, default=60)
    p.add_argument("--pairs", type=int, default=25)
    p.add_argument("--dof", default="SHOULDER,ELBOW")
    p.add_argument("--targets", type=int, default=10, help="targets per episode (the evaluation's cost)")
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--cpus", type=int, default=os.cpu_count())
    p.add_argument("--out", default="target/bench/ray_es.json")
    a = p.parse_args()
    import ray

    import praxis
    from praxis.ray import train_es

    ray.init(address=os.environ.get("RAY_ADDRESS") or None, num_cpus=None if os.environ.get("RAY_ADDRESS") else a.cpus,
             include_dashboard=False, log_to_driver=False)
    cfg = {"dof": a.dof.split(","), "episodes": a.episodes, "es_pairs": a.pairs, "targets_per_episode": a.targets,
           "eval_targets": 100, "seed": 1}
    times = {"in-process": [], "1 actor": [], f"{a.workers} actors": []}
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(a.repeats):
            for name in times:
                out = Path(tmp) / f"{name.replace(' ', '-')}-{r}"
                # Timed from the first generation's end to the last's: the actors' start (a
                # new process importing praxis, once per run) is left out.
                stamps = []
                tick = lambda m: stamps.append(time.perf_counter())  # noqa: E731
                if name == "in-process":
                    praxis.train("blackbox", cfg, out, on_progress=tick)
                else:
                    train_es(cfg, out, num_workers=int(name.split()[0]), on_progress=tick)
                times[name].append((stamps[-1] - stamps[0]) / (len(stamps) - 1))
                ref = Path(tmp) / "in-process-0" / "model" / "weights.safetensors"
                assert filecmp.cmp(ref, out / "model" / "weights.safetensors", shallow=False), name
                print(f"round {r}: {name}: {1e3 * times[name][-1]:.1f} ms per generation", flush=True)
    gps = {k: 1.0 / statistics.median(v) for k, v in times.items()}
    result = {
        "config": cfg,
        "seconds_per_generation": times,
        "generations_per_s": gps,
        "speedup_vs_1_actor": {k: v / gps["1 actor"] for k, v in gps.items()},
        "identical_networks": True,
    }
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(json.dumps(result, indent=2))
    for k, v in gps.items():
        print(f"{k}: {v:.1f} generations/s ({result['speedup_vs_1_actor'][k]:.2f}x 1 actor)")
    print("every run ended with the same network, byte for byte")


if __name__ == "__main__":
    main()
