#!/usr/bin/env bash
# praxis from Python against panda-gym, side by side in one run: a Python loop of random
# actions, 16 envs (native vector env vs AsyncVectorEnv), and Stable-Baselines3 PPO on each
# until 95 % success. Installs the package (built with the dist profile), gymnasium, panda-gym,
# Stable-Baselines3 and torch into a virtualenv of their own (target/bench-python-venv),
# never into praxis; runs the Python tests there too (SB3's env checker included).
# Usage: scripts/bench_python.sh [--ppo-timesteps N] [--steps N] [--vector-steps N]
set -euo pipefail
cd "$(dirname "$0")/.."
out=target/bench
mkdir -p "$out"
venv=target/bench-python-venv
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import stable_baselines3, panda_gym, torch, h5py, pytest, moviepy" 2>/dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet torch stable-baselines3 panda-gym gymnasium h5py pytest moviepy
fi
echo "== building the package (release) into $venv"
MATURIN_PEP517_ARGS="--profile dist" "$venv/bin/pip" install --quiet --force-reinstall --no-deps ./python
cargo build --profile dist -q -p praxis
echo "== Python tests with SB3 installed"
PRAXIS_BIN="$PWD/target/dist/praxis" "$venv/bin/python" -m pytest -q python/tests
echo "== the Rust side: praxis env bench"
target/dist/praxis env bench --steps 2000 --out "$out/env.json" > /dev/null
rust_sps=$(python3 -c "import json; print(json.load(open('$out/env.json'))['panda_reach_v0_steps_per_s'])")
echo "== side by side"
"$venv/bin/python" scripts/bench_python.py --rust-sps "$rust_sps" --out "$out/python.json" "$@" 2>&1 \
  | grep -v -e "^pybullet build time" -e "^argv"
echo "figures: $out/python.json"
