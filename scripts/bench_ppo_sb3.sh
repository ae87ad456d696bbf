#!/usr/bin/env bash
# Side-by-side PPO: praxis's `reach` preset (PandaReach-v0: panda-gym's motion, 20 × 2 ms of PyBullet's motors on the joint-space backend) vs Stable-Baselines3 on
# panda-gym's PandaReachDense-v3, same settings, same machine, same run, one after the other.
# Both stop counting at 95 % success over the last 100 training episodes. Installs SB3 and
# panda-gym into a virtualenv of their own (target/bench-venv), never into praxis.
# Usage: scripts/bench_ppo_sb3.sh [MAX_TIMESTEPS]
set -euo pipefail
cd "$(dirname "$0")/.."
max=${1:-200000}
out=target/bench
mkdir -p "$out"
venv=target/bench-venv
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import stable_baselines3, panda_gym, torch" 2>/dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet torch stable-baselines3 panda-gym gymnasium
fi
cargo build --profile dist -q -p praxis
rm -rf "$out/ppo-reach"
target/dist/praxis rl train --preset reach --total-timesteps "$max" --out "$out/ppo-reach"
"$venv/bin/python" scripts/bench_ppo_sb3.py --max-timesteps "$max" --threads "$(nproc)" --out "$out/sb3_reach.json" 2>/dev/null \
  | grep -v -e "^pybullet build time" -e "^argv" || true
python3 - "$out" <<'PY'
import csv, json, sys
d = sys.argv[1]
rows = list(csv.DictReader(open(f"{d}/ppo-reach/metrics.csv")))
# As SB3's callback: the success rate of the last 100 finished training episodes, checked
# after every episode (praxis writes them to episodes.csv, in the order they finished).
window, reached = [], None
for e in csv.DictReader(open(f"{d}/ppo-reach/episodes.csv")):
    window = (window + [1.0 if e["success"] in ("true", "1", "1.0") else 0.0])[-100:]
    if reached is None and len(window) >= 100 and sum(window) / len(window) >= 0.95:
        reached = (int(float(e["timesteps"])), float(e["seconds"]))
last = rows[-1]
sps = float(last["timesteps"]) / float(last["seconds"])
peer = json.load(open(f"{d}/sb3_reach.json"))
print(f"praxis PPO on PandaReach-v0: {sps:.0f} steps/s; 95 % success (last 100 episodes) "
      + (f"at {reached[0]} steps, {reached[1]:.1f} s" if reached else "not reached"))
print(f"steps/s ratio: {sps / peer['sb3_steps_per_s']:.1f}x (target >= 10x)")
if reached and peer["sb3_seconds_to_95"]:
    print(f"wall time to 95 % ratio: {peer['sb3_seconds_to_95'] / reached[1]:.1f}x (target >= 10x); "
          f"timesteps: praxis {reached[0]} vs SB3 {peer['sb3_timesteps_to_95']}")
json.dump({"praxis_steps_per_s": sps, "praxis_to_95": reached, "sb3": peer}, open(f"{d}/ppo_vs_sb3.json", "w"), indent=2)
PY
