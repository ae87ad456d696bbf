#!/usr/bin/env bash
# Distributed ES scaling: the same black-box ES in-process, on 1 and on N Ray actors (see
# scripts/bench_ray_es.py). Installs ray[tune] into target/bench-venv, never into praxis.
# Usage: scripts/bench_ray_es.sh [ARGS for bench_ray_es.py, e.g. --episodes 100 --workers 2]
set -euo pipefail
cd "$(dirname "$0")/.."
venv=target/bench-venv
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import ray.tune" 2>/dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet "ray[tune]" numpy gymnasium
fi
MATURIN_PEP517_ARGS="--profile dist" "$venv/bin/pip" install --quiet --force-reinstall --no-deps ./python
"$venv/bin/python" scripts/bench_ray_es.py "$@"
