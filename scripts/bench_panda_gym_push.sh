#!/usr/bin/env bash
# PandaPush-v3 and PandaSlide-v3 against panda-gym's: scripted pushes replayed step by step
# (object within 1 cm, end effector within 5 mm) and a scripted pusher's success rate over
# 200 seeds on both (within 5 points). Installs panda-gym, pybullet and the praxis package
# into a virtualenv of its own (target/bench-venv), never into praxis.
# Usage: scripts/bench_panda_gym_push.sh [--seeds N] [--record crates/praxis-env/tests/fixtures/panda_gym_push]
set -euo pipefail
cd "$(dirname "$0")/.."
venv=target/bench-venv
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import pybullet, panda_gym, gymnasium" 2>/dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet pybullet numpy gymnasium panda-gym
fi
"$venv/bin/pip" install --quiet ./python
"$venv/bin/python" scripts/panda_gym_push_replay.py "$@" 2>&1 | grep -v -e "^pybullet build time" -e "^argv"
