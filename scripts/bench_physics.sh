#!/usr/bin/env bash
# Physics steps/s of the 9-DoF Panda side by side, one core each, same run: praxis's
# joint-space backend (semi-implicit Euler, RK4) and rapier, MuJoCo's mj_step (loading
# praxis's own bundled URDF, contacts on and off) and PyBullet's stepSimulation, at 1 ms,
# 2 ms and 1/240 s. Installs mujoco and pybullet into a virtualenv of their own
# (target/bench-venv), never into praxis.
# Usage: scripts/bench_physics.sh [STEPS]
set -euo pipefail
cd "$(dirname "$0")/.."
steps=${1:-20000}
out=target/bench
mkdir -p "$out"
venv=target/bench-venv
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import mujoco, pybullet" 2>/dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet mujoco pybullet numpy
fi
cargo build --profile dist -q -p praxis
pin=""
if command -v taskset >/dev/null; then pin="taskset -c 0"; fi
$pin target/dist/praxis bench physics --steps "$steps" --out "$out/praxis_physics.json" > /dev/null
$pin "$venv/bin/python" scripts/bench_physics_peers.py --steps "$steps" --out "$out/peers_physics.json" 2>/dev/null \
  | grep -v -e "^pybullet build time" || true
python3 - "$out" <<'PY'
import json, sys
d = sys.argv[1]
ours = json.load(open(f"{d}/praxis_physics.json"))
peer = json.load(open(f"{d}/peers_physics.json"))
print(f"{'dt (s)':>9} {'articulated':>12} {'(RK4)':>9} {'rapier':>9} {'MuJoCo':>9} {'(no contact)':>12} {'PyBullet':>9}   articulated / MuJoCo")
for o, p in zip(ours, peer):
    ratio = o["articulated_steps_per_s"] / p["mujoco_steps_per_s"]
    ratio_nc = o["articulated_steps_per_s"] / p["mujoco_no_contact_steps_per_s"]
    print(f"{o['timestep']:>9.6f} {o['articulated_steps_per_s']:>12.0f} {o['articulated_rk4_steps_per_s']:>9.0f} "
          f"{o['rapier_steps_per_s']:>9.0f} {p['mujoco_steps_per_s']:>9.0f} {p['mujoco_no_contact_steps_per_s']:>12.0f} "
          f"{p['pybullet_steps_per_s']:>9.0f}   {ratio:.2f}x ({ratio_nc:.2f}x without contacts) (target >= 1)")
PY
