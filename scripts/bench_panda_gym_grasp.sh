#!/usr/bin/env bash
# PandaPickAndPlace-v3, PandaStack-v3 and PandaFlip-v3 against panda-gym's, with praxis's
# scripted experts driving both: a grasp-lift-carry replayed step by step (cube within 1 cm
# up to the grasp, 2 cm carried) and each expert's success rate over 200 seeds on both
# (within 5 points). Installs panda-gym, pybullet and the praxis package into a virtualenv
# of its own (target/bench-venv), never into praxis.
# Usage: scripts/bench_panda_gym_grasp.sh [--seeds N] [--tasks A,B] [--record crates/praxis-env/tests/fixtures/panda_gym_grasp]
set -euo pipefail
cd "$(dirname "$0")/.."
venv=target/bench-venv
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import pybullet, panda_gym, gymnasium" 2>/dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet pybullet numpy gymnasium panda-gym
fi
"$venv/bin/pip" install --quiet ./python
"$venv/bin/python" scripts/panda_gym_grasp.py "$@" 2>&1 | grep -v -e "^pybullet build time" -e "^argv"
