#!/usr/bin/env bash
# The URDF corpus figure of docs/robot.md: every .urdf of pybullet_data and
# example-robot-data that PyBullet loads, loaded by `praxis robot show`. Installs PyBullet and
# example-robot-data into a virtualenv of their own (target/urdf-corpus-venv), never into
# praxis. Usage: scripts/bench_urdf_corpus.sh
set -euo pipefail
cd "$(dirname "$0")/.."
out=target/bench
mkdir -p "$out"
venv=target/urdf-corpus-venv
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import numpy, pybullet, pybullet_data, cmeel" 2>/dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet numpy pybullet example-robot-data
fi
cargo build --release -q -p praxis
"$venv/bin/python" scripts/urdf_corpus.py --praxis target/release/praxis --out "$out/urdf_corpus.json"
echo "details: $out/urdf_corpus.json"
