#!/usr/bin/env bash
# A real two-node Ray cluster on loopback for the Ray tests (CI and local):
#   scripts/ray_cluster.sh start PYTHON_VENV   # head (1 CPU) + a second node (1 CPU); prints the address
#   scripts/ray_cluster.sh stop PYTHON_VENV
# The head listens on 127.0.0.1:${PRAXIS_RAY_PORT:-6390}. Node deaths are detected within ~2 s
# (health checks every 500 ms, 4 misses), so the node-failure test stays short.
# Ray's token authentication (on by default) is kept: the cluster's token is the file
# $RAY_AUTH_TOKEN_PATH (default VENV/ray-auth-token, made here if missing), and every
# client and node of the cluster needs RAY_AUTH_TOKEN_PATH set to it.
set -euo pipefail
cmd=${1:?usage: ray_cluster.sh start|stop VENV}
venv=${2:?usage: ray_cluster.sh start|stop VENV}
ray="$venv/bin/ray"
port=${PRAXIS_RAY_PORT:-6390}
export RAY_health_check_period_ms=500 RAY_health_check_failure_threshold=4 RAY_health_check_timeout_ms=500
export RAY_USAGE_STATS_ENABLED=0
export RAY_AUTH_TOKEN_PATH=${RAY_AUTH_TOKEN_PATH:-$venv/ray-auth-token}
case "$cmd" in
  start)
    if [ ! -s "$RAY_AUTH_TOKEN_PATH" ]; then
      (umask 077 && "$venv/bin/python" -c "import secrets; print(secrets.token_hex(32), end='')" \
        > "$RAY_AUTH_TOKEN_PATH")
    fi
    "$ray" start --head --node-ip-address 127.0.0.1 --port "$port" --num-cpus 1 \
      --include-dashboard false --disable-usage-stats >/dev/null
    "$ray" start --address "127.0.0.1:$port" --node-ip-address 127.0.0.1 --num-cpus 1 \
      --disable-usage-stats >/dev/null
    echo "127.0.0.1:$port"
    ;;
  stop)
    "$ray" stop --force >/dev/null 2>&1 || true
    ;;
  *)
    echo "ray_cluster.sh: unknown command $cmd (start or stop)" >&2
    exit 2
    ;;
esac
