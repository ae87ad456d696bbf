#!/usr/bin/env bash
# PandaReach-v0 against panda-gym's PandaReachDense-v3 step by step: the same action
# sequences replayed in both, the per-step end-effector deviation printed (target <= 5 mm
# per step over 50 steps). Installs the praxis package, gymnasium and panda-gym into a
# virtualenv of its own (target/bench-python-venv), never into praxis.
# Usage: scripts/bench_panda_gym_replay.sh [--record crates/praxis-env/tests/fixtures/panda_gym_reach]
set -euo pipefail
cd "$(dirname "$0")/.."
venv=target/bench-python-venv
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import panda_gym, gymnasium" 2>/dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet panda-gym gymnasium numpy
fi
"$venv/bin/pip" install --quiet --force-reinstall --no-deps ./python
"$venv/bin/python" scripts/panda_gym_replay.py --out target/bench/panda_gym_replay.json "$@" 2>&1 \
  | grep -v -e "^pybullet build time" -e "^argv"
