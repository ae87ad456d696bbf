#!/usr/bin/env bash
# praxis's panda-gym tasks against panda-gym itself, side by side in one run: env steps/s
# of Reach, Push, Slide, PickAndPlace, Stack and Flip (random actions, each pinned to one core), and from Python one
# env and a vector env of 16 (praxis's native one against Gymnasium's AsyncVectorEnv over
# panda-gym; both use both cores). Installs its peers (pybullet, panda-gym) into a
# virtualenv of its own (target/bench-venv) with praxis built into it; never into praxis.
# The two sides alternate for ROUNDS rounds and each figure is its side's best round: the
# shared machine's speed drifts by tens of percent within minutes, and a side measured only
# once, after the other, reads that drift as a ratio.
# Usage: scripts/bench_tasks.sh [ENV_STEPS] [ROUNDS]
set -euo pipefail
cd "$(dirname "$0")/.."
steps=${1:-2000}
rounds=${2:-3}
out=target/bench
mkdir -p "$out"
venv=target/bench-venv
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import pybullet, panda_gym, gymnasium" 2>/dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet pybullet numpy gymnasium panda-gym
fi
"$venv/bin/pip" install --quiet ./python
cargo build --profile dist -q -p praxis
pin=""
if command -v taskset >/dev/null; then pin="taskset -c 0"; fi
ids=PandaReach-v3,PandaPush-v3,PandaSlide-v3,PandaPickAndPlace-v3,PandaStack-v3,PandaFlip-v3
for r in $(seq "$rounds"); do
  echo "round $r of $rounds"
  $pin target/dist/praxis env bench --ids "$ids" --steps "$steps" --out "$out/praxis_tasks_$r.json"
  "$venv/bin/python" scripts/bench_tasks_peers.py --env-steps "$steps" --out "$out/peers_tasks_$r.json" 2>/dev/null \
    | grep -v -e "^pybullet build time" -e "^argv" || true
done
python3 - "$out" "$rounds" <<'PY'
import json, sys
d, rounds = sys.argv[1], int(sys.argv[2])
def best(name):
    runs = [json.load(open(f"{d}/{name}_{r}.json")) for r in range(1, rounds + 1)]
    return {k: max(run[k] for run in runs) for k in runs[0]}
ours = best("praxis_tasks")
peer = best("peers_tasks")
print(f"best of {rounds} rounds:")
targets = {"PandaReach-v3": 20, "PandaPush-v3": 20, "PandaSlide-v3": 10,
           "PandaPickAndPlace-v3": 10, "PandaStack-v3": 10, "PandaFlip-v3": 10}
ratios = {}
for task, target in targets.items():
    r = ours[task] / peer[f"panda_gym {task}"]
    py = peer[f"praxis python {task}"] / peer[f"panda_gym {task}"]
    ratios[task] = r
    print(f"{task}: praxis {ours[task]:.0f} vs panda-gym {peer[f'panda_gym {task}']:.0f} env steps/s = {r:.1f}x "
          f"(target >= {target}x); from Python {peer[f'praxis python {task}']:.0f} = {py:.1f}x")
v = peer["praxis native vector(16) PandaPush-v3"] / peer["panda_gym AsyncVectorEnv(16) PandaPush-v3"]
print(f"16 envs of PandaPush-v3: praxis native vector {peer['praxis native vector(16) PandaPush-v3']:.0f} vs "
      f"AsyncVectorEnv over panda-gym {peer['panda_gym AsyncVectorEnv(16) PandaPush-v3']:.0f} steps/s = {v:.1f}x")
json.dump({"praxis": ours, "peers": peer, "ratios": ratios, "vector_ratio": v},
          open(f"{d}/tasks_vs_panda_gym.json", "w"), indent=2)
PY
