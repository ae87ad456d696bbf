#!/usr/bin/env bash
# Side-by-side environment benchmark: praxis vs PyBullet and panda-gym, same machine, same
# run, both pinned to one core (the vector-env figure uses both cores). Installs the peers
# into a virtualenv of their own (target/bench-venv), never into praxis.
# Usage: scripts/bench_env.sh [ENV_STEPS]
set -euo pipefail
cd "$(dirname "$0")/.."
steps=${1:-2000}
out=target/bench
mkdir -p "$out"
venv=target/bench-venv
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import pybullet, panda_gym, gymnasium" 2>/dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet pybullet numpy gymnasium panda-gym
fi
cargo build --profile dist -q -p praxis
pin=""
if command -v taskset >/dev/null; then pin="taskset -c 0"; fi
target/dist/praxis env bench --steps "$steps" --out "$out/praxis_env.json"
$pin "$venv/bin/python" scripts/bench_env_peers.py --env-steps "$steps" --physics-steps $((steps * 10)) \
  --out "$out/peers_env.json" 2>/dev/null | grep -v -e "^pybullet build time" -e "^argv" || true
python3 - "$out" <<'PY'
import json, sys
d = sys.argv[1]
ours = json.load(open(f"{d}/praxis_env.json"))
peer = json.load(open(f"{d}/peers_env.json"))
phys = ours["physics_steps_per_s"] / peer["pybullet_physics_steps_per_s"]
reach = ours["reach_env_steps_per_s"] / peer["panda_gym_reach_joints_steps_per_s"]
rbs = ours["reach_env_steps_per_s_reset_based"] / peer["panda_gym_reach_joints_steps_per_s"]
print(f"physics steps/s at 1/240 s: praxis on rapier {ours['physics_steps_per_s']:.0f} vs PyBullet "
      f"{peer['pybullet_physics_steps_per_s']:.0f} = {phys:.2f}x")
print(f"reach env steps/s (0.04 s per step): praxis dynamic on rapier {ours['reach_env_steps_per_s']:.0f} vs panda-gym "
      f"PandaReachJoints-v3 {peer['panda_gym_reach_joints_steps_per_s']:.0f} = {reach:.2f}x (target >= 20x); "
      f"praxis reset-based = {rbs:.0f}x")
coarse = ours["reach_env_steps_per_s_0_02"] / peer["panda_gym_reach_joints_steps_per_s"]
ee = ours["panda_reach_v0_steps_per_s"] / peer["panda_gym_reach_dense_steps_per_s"]
print(f"  the same on 2 x 0.02 s physics steps: praxis {ours['reach_env_steps_per_s_0_02']:.0f} = {coarse:.1f}x")
art = ours["reach_env_steps_per_s_articulated"] / peer["panda_gym_reach_joints_steps_per_s"]
print(f"  the 10 x 0.004 s task on the joint-space backend (physics=articulated): praxis {ours['reach_env_steps_per_s_articulated']:.0f} = {art:.1f}x (target >= 20x)")
fine = ours["reach_env_steps_per_s_articulated_2ms"] / peer["panda_gym_reach_joints_steps_per_s"]
print(f"  at panda-gym's own resolution, 20 x 2 ms, joint-space backend: praxis {ours['reach_env_steps_per_s_articulated_2ms']:.0f} = {fine:.1f}x (target >= 20x)")
print(f"PandaReach-v0 vs panda-gym PandaReachDense-v3 (end-effector actions): praxis "
      f"{ours['panda_reach_v0_steps_per_s']:.0f} vs {peer['panda_gym_reach_dense_steps_per_s']:.0f} = {ee:.1f}x (target >= 20x)")
print(f"reset-based vs dynamic: {ours['reset_based_speedup']:.0f}x; vector env 2 threads vs 1: "
      f"{ours['vector_scaling_2_threads']:.2f}x")
json.dump({"praxis": ours, "peers": peer, "physics_ratio": phys, "reach_ratio": reach, "reach_ratio_0_02": coarse,
           "panda_reach_ratio": ee, "reach_ratio_reset_based": rbs},
          open(f"{d}/env_vs_peers.json", "w"), indent=2)
PY
