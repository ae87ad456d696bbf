#!/usr/bin/env bash
# praxis's TQC + HER against sb3-contrib's TQC + Stable-Baselines3's HerReplayBuffer on
# panda-gym, side by side in one run on the same 2 threads, with RL Baselines3 Zoo's recipes:
#   1. PandaReach-v3 (sparse), the zoo's Reach recipe: env steps and training seconds to the
#      first evaluation (100 deterministic episodes, every 1000 steps) at >= 95 % success,
#      and steps/s (evaluation time excluded on both sides);
#   2. PandaPush-v3 (sparse), the zoo's her-defaults recipe: steps/s over a short run;
#   3. the per-gradient-step cost of TQC on the Reach and Push shapes (batch 256 and 2048),
#      praxis's NN core against PyTorch's.
# Installs its peers (torch, stable-baselines3, sb3-contrib, pybullet, panda-gym) into a
# virtualenv of its own (target/bench-venv); never into praxis.
# Usage: scripts/bench_her_sb3.sh [PUSH_STEPS]
set -euo pipefail
cd "$(dirname "$0")/.."
push_steps=${1:-300}
out=target/bench/her
mkdir -p "$out"
venv=target/bench-venv
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import torch, sb3_contrib, panda_gym" 2>/dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet numpy gymnasium pybullet panda-gym torch stable-baselines3 sb3-contrib
fi
cargo build --profile dist -q -p praxis
praxis=target/dist/praxis
export RAYON_NUM_THREADS=2
peer() { "$venv/bin/python" scripts/bench_her_sb3.py "$@" 2>&1 | grep -v -e "^pybullet build time" -e "^argv" -e "Warn" || true; }

echo "== PandaReach-v3, TQC + HER, RL Zoo's recipe"
rm -rf "$out/reach"
$praxis rl train --algo tqc --preset reach --out "$out/reach" --overwrite >/dev/null
peer reach --threads 2 --out "$out/sb3_reach.json"

echo "== PandaPush-v3, TQC + HER, RL Zoo's recipe, $push_steps steps"
rm -rf "$out/push"
$praxis rl train --algo tqc --preset push --total-timesteps "$push_steps" --eval-episodes 0 \
  --out "$out/push" --overwrite >/dev/null
peer push --threads 2 --timesteps "$push_steps" --out "$out/sb3_push.json"

echo "== one TQC gradient step"
$praxis bench offpolicy --algo tqc --obs-dim 9 --act-dim 3 --hidden 64,64 --n-critics 1 \
  --batch-size 256 --updates 200 --out "$out/praxis_update_reach.json"
peer update --threads 2 --obs-dim 9 --act-dim 3 --hidden 64,64 --n-critics 1 --batch-size 256 \
  --updates 200 --out "$out/sb3_update_reach.json"
$praxis bench offpolicy --algo tqc --obs-dim 25 --act-dim 4 --hidden 512,512,512 --n-critics 2 \
  --batch-size 256,2048 --updates 10 --out "$out/praxis_update_push.json"
peer update --threads 2 --obs-dim 25 --act-dim 4 --hidden 512,512,512 --n-critics 2 \
  --batch-size 256,2048 --updates 10 --out "$out/sb3_update_push.json"

python3 - "$out" <<'PY'
import csv, json, sys
d = sys.argv[1]
rows = list(csv.DictReader(open(f"{d}/reach/metrics.csv")))
first = next((r for r in rows if float(r["eval_success_rate"]) >= 0.95), None)
sb3 = json.load(open(f"{d}/sb3_reach.json"))
ours_sps = int(rows[-1]["timesteps"]) / float(rows[-1]["train_seconds"])
print(f"PandaReach-v3: praxis {ours_sps:.0f} vs SB3 {sb3['steps_per_s']:.0f} steps/s = {ours_sps / sb3['steps_per_s']:.1f}x")
summary = {"reach_steps_per_s": [ours_sps, sb3["steps_per_s"]]}
if first and sb3["steps_to_95"]:
    t_ours, t_sb3 = float(first["train_seconds"]), sb3["train_seconds_to_95"]
    print(f"  to >= 95 % evaluation success: praxis {first['timesteps']} steps, {t_ours:.1f} s; "
          f"SB3 {sb3['steps_to_95']} steps, {t_sb3:.1f} s: {t_sb3 / t_ours:.1f}x less wall time (target >= 10x)")
    summary["reach_to_95"] = {"praxis": [int(first["timesteps"]), t_ours], "sb3": [sb3["steps_to_95"], t_sb3]}
else:
    print(f"  95 % not reached: praxis {first and first['timesteps']}, SB3 {sb3['steps_to_95']}")
push = list(csv.DictReader(open(f"{d}/push/metrics.csv")))
p_ours = int(push[-1]["timesteps"]) / float(push[-1]["train_seconds"])
p_sb3 = json.load(open(f"{d}/sb3_push.json"))["steps_per_s"]
print(f"PandaPush-v3 (zoo recipe): praxis {p_ours:.1f} vs SB3 {p_sb3:.1f} steps/s = {p_ours / p_sb3:.1f}x")
summary["push_steps_per_s"] = [p_ours, p_sb3]
for shape in ["reach", "push"]:
    a = json.load(open(f"{d}/praxis_update_{shape}.json"))["rows"]
    b = json.load(open(f"{d}/sb3_update_{shape}.json"))["rows"]
    for x, y in zip(a, b):
        r = y["seconds_per_update"] / x["seconds_per_update"]
        print(f"TQC gradient step, {shape} shapes, batch {x['batch_size']}: praxis {x['seconds_per_update'] * 1e3:.2f} ms "
              f"vs PyTorch {y['seconds_per_update'] * 1e3:.2f} ms = {r:.1f}x")
        summary[f"update_{shape}_{x['batch_size']}"] = [x["seconds_per_update"], y["seconds_per_update"]]
json.dump(summary, open(f"{d}/her_vs_sb3.json", "w"), indent=2)
PY
