#!/usr/bin/env bash
# Side-by-side FK throughput: praxis vs PyBullet's reset-based FK loop, same machine, same
# run, both pinned to one core. Installs PyBullet into a virtualenv of its own
# (target/bench-venv), never into praxis. Usage: scripts/bench_fk_pybullet.sh [SAMPLES]
set -euo pipefail
cd "$(dirname "$0")/.."
samples=${1:-50000}
out=target/bench
mkdir -p "$out"
venv=target/bench-venv
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import pybullet, numpy" 2>/dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet pybullet numpy
fi
cargo build --profile dist -q -p praxis
pin=""
if command -v taskset >/dev/null; then pin="taskset -c 0"; fi
$pin target/dist/praxis bench kinematics --samples "$samples" --ik-samples 10000 --out "$out/praxis_kinematics.json"
$pin "$venv/bin/python" scripts/bench_fk_pybullet.py --samples "$samples" --out "$out/pybullet_fk.json" 2>/dev/null | grep -v "^pybullet build time" || true
python3 - "$out" <<'PY'
import json, sys
d = sys.argv[1]
ours = json.load(open(f"{d}/praxis_kinematics.json"))
peer = json.load(open(f"{d}/pybullet_fk.json"))
ratio = ours["fk_samples_per_s"] / peer["fk_samples_per_s"]
line = (f"FK throughput, one core: praxis {ours['fk_samples_per_s']:.0f}/s vs PyBullet "
        f"{peer['fk_samples_per_s']:.0f}/s = {ratio:.0f}x (target >= 100x)")
print(line)
print(f"IK: {ours['ik_ms_per_solve']:.4f} ms per position-only solve at "
      f"{100 * ours['ik_success_rate']:.2f}% success (target <= 0.1 ms at >= 99.5%); full pose "
      f"{ours['ik_pose_ms_per_solve']:.4f} ms at {100 * ours['ik_pose_success_rate']:.2f}% "
      f"(TRAC-IK publishes 0.37 ms at 99.88%)")
json.dump({"praxis": ours, "pybullet": peer, "fk_ratio": ratio}, open(f"{d}/fk_vs_pybullet.json", "w"), indent=2)
PY
