#!/usr/bin/env bash
# RLlib's PPO (new API stack, torch) on praxis's PandaReach-v0 (tune.register_env, praxis's
# native vector env per env runner) until 95 % success, then on panda-gym's
# PandaReachDense-v3 for the steps/s figure; same settings, same machine, one after the
# other. Installs ray[rllib], torch and panda-gym into target/bench-venv, never into praxis.
# Usage: scripts/bench_rllib.sh [MAX_TIMESTEPS [PEER_TIMESTEPS]]
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p target/bench
venv=target/bench-venv
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import ray.rllib, torch, panda_gym" 2>/dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet torch panda-gym gymnasium "ray[rllib]"
fi
MATURIN_PEP517_ARGS="--profile dist" "$venv/bin/pip" install --quiet --force-reinstall --no-deps ./python
"$venv/bin/python" scripts/bench_rllib.py --max-timesteps "${1:-300000}" --peer-timesteps "${2:-40000}" \
  --out target/bench/rllib.json 2>&1 | grep -v -e "^pybullet build time" -e "^argv"
