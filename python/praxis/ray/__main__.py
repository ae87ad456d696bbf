"""``python -m praxis.ray``: sweeps on Ray Tune and the distributed evolution strategy.

python -m praxis.ray sweep                       # the example: PPO trial 75, lr × schedule × seed
python -m praxis.ray sweep --grid learning_rate=1e-4,3e-4 --set total_timesteps=200000
python -m praxis.ray sweep --learner blackbox --grid es_learning_rate=0.01,0.03 --grid seed=0,1
python -m praxis.ray es --out runs/es-ray --workers 2 --set episodes=2000
python -m praxis.ray sweep --address 10.0.0.5:6379   # an existing cluster (or RAY_ADDRESS)
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path


def _value(text: str):
    try:
        return json.loads(text)
    except ValueError:
        return text


def _pairs(items, what: str, many: bool) -> dict:
    out = {}
    for item in items or []:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise SystemExit(f"praxis.ray: {what} {item!r}: expected KEY=VALUE")
        out[key.strip()] = [_value(v) for v in value.split(",")] if many else _value(value)
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m praxis.ray", description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="command", required=True)
    s = sub.add_parser("sweep", help="a grid sweep of a learner on Ray Tune with ASHA")
    s.add_argument("--learner", default="ppo", help="ppo, sac, td3, tqc, ik, blackbox, pitch or benchmark [ppo]")
    s.add_argument("--preset", help="a preset of ppo (e.g. 75) or of sac/td3/tqc (e.g. reach) [ppo: 75; others: point]")
    s.add_argument("--grid", action="append", metavar="KEY=V1,V2", help="a swept key (repeatable) [the example grid]")
    s.add_argument("--set", action="append", metavar="KEY=VALUE", help="a fixed key (repeatable)")
    s.add_argument("--metric", default="success_rate", help="ASHA's metric, maximised [success_rate]")
    s.add_argument("--no-asha", action="store_true", help="run every trial to the end")
    s.add_argument("--grace", type=int, help="ASHA's first rung (progress units) [max_t / 10]")
    s.add_argument("--cpus-per-trial", type=int, default=1)
    s.add_argument("--max-failures", type=int, default=3, help="restarts of a failed trial from its checkpoint [3]")
    s.add_argument(
        "--eval-episodes", type=int, default=100, help="PPO, SAC, TD3, TQC: deterministic episodes at the end [100]"
    )
    s.add_argument("--address", help="an existing Ray cluster (also RAY_ADDRESS) [a local Ray]")
    s.add_argument("--out", type=Path, help="the run folder; an existing one is resumed [runs/sweep-<time>]")
    e = sub.add_parser("es", help="black-box ES with each generation split across Ray actors")
    e.add_argument("--set", action="append", metavar="KEY=VALUE", help="a key of blackbox's config.txt (repeatable)")
    e.add_argument("--workers", type=int, default=2, help="Ray actors [2]")
    e.add_argument("--cpus-per-worker", type=int, default=1)
    e.add_argument("--resume", action="store_true", help="continue the run in --out from its checkpoint")
    e.add_argument("--address", help="an existing Ray cluster (also RAY_ADDRESS) [a local Ray]")
    e.add_argument("--out", type=Path, help="the run folder [runs/es-ray-<time>]")
    a = p.parse_args(argv)

    import ray

    from .. import PraxisError

    stamp = time.strftime("%Y%m%d-%H%M%S")
    try:
        if a.address:
            ray.init(address=a.address)
        if a.command == "sweep":
            from .sweep import sweep

            out = a.out or Path("runs") / f"sweep-{stamp}"
            grid = _pairs(a.grid, "--grid", True) or None
            rows = sweep(
                out,
                learner=a.learner,
                preset=a.preset or ("75" if a.learner == "ppo" else None),
                grid=grid,
                fixed=_pairs(a.set, "--set", False),
                metric=a.metric,
                asha=not a.no_asha,
                grace=a.grace,
                cpus_per_trial=a.cpus_per_trial,
                max_failures=a.max_failures,
                eval_episodes=a.eval_episodes,
            )
            print((Path(out) / "summary.md").read_text())
            print(f"{len(rows)} trials; table, figure and Tune's storage in {out}")
        else:
            from .es import train_es

            out = a.out or Path("runs") / f"es-ray-{stamp}"
            last = [0.0]

            def progress(m: dict) -> None:
                now = time.time()
                if now - last[0] >= 5:
                    last[0] = now
                    print(
                        f"generation {m['generation']}  evaluations {m['evaluations']}  loss {m['loss_mean']:.4f}",
                        flush=True,
                    )

            r = train_es(
                _pairs(a.set, "--set", False),
                out,
                num_workers=a.workers,
                cpus_per_worker=a.cpus_per_worker,
                resume=a.resume,
                on_progress=progress,
            )
            print(json.dumps(r, indent=2))
            print(f"run folder: {out}")
    except (ValueError, FileExistsError, FileNotFoundError, PraxisError) as err:
        print(f"praxis.ray: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("praxis.ray: interrupted; run the same command (with --resume for es) to continue", file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(main())
