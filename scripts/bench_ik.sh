#!/usr/bin/env bash
# Side-by-side supervised-IK benchmark, same machine, same run: the 3-256-128-7 network's
# epoch time vs PyTorch CPU (same samples, batch sizes and thread count) and dataset
# generation vs PyBullet's reset-based loop; plus Algorithm 3.1 on 10^6 samples. Installs
# the peers into a virtualenv of their own (target/bench-venv), never into praxis.
# Usage: scripts/bench_ik.sh [DATASET_SAMPLES]
set -euo pipefail
cd "$(dirname "$0")/.."
samples=${1:-1000000}
out=target/bench
mkdir -p "$out"
venv=target/bench-venv
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import torch, pybullet, h5py, numpy" 2>/dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet torch pybullet h5py numpy
fi
cargo build --profile dist -q -p praxis
threads=$(nproc)
target/dist/praxis bench ik --samples "$samples" --out "$out/praxis_ik.json"
"$venv/bin/python" scripts/bench_ik_peers.py --threads "$threads" --dataset-samples $((samples / 10)) \
  --out "$out/peers_ik.json" 2>/dev/null | grep -v "^pybullet build time" || true
python3 - "$out" "$threads" <<'PY'
import json, sys
d, threads = sys.argv[1], sys.argv[2]
ours = json.load(open(f"{d}/praxis_ik.json"))
peer = json.load(open(f"{d}/peers_ik.json"))
ratios = {}
for k in sorted(ours):
    if k.startswith("epoch_seconds_batch_") and k in peer:
        ratios[k] = peer[k] / ours[k]
        print(f"{k.replace('epoch_seconds_', 'epoch, ')}: praxis {ours[k]:.3f} s vs PyTorch {peer[k]:.3f} s "
              f"= {ratios[k]:.2f}x ({threads} threads; target >= 1)")
w = max(int(k.split("_")[4]) for k in ours if k.startswith("dataset_samples_per_s_"))
ds = ours[f"dataset_samples_per_s_{w}_workers"] / peer["pybullet_dataset_samples_per_s"]
ds1 = ours["dataset_samples_per_s_1_workers"] / peer["pybullet_dataset_samples_per_s"]
print(f"dataset samples/s: praxis {ours[f'dataset_samples_per_s_{w}_workers']:.0f} ({w} workers) vs PyBullet "
      f"loop {peer['pybullet_dataset_samples_per_s']:.0f} (1 process) = {ds:.0f}x; one praxis worker = {ds1:.0f}x")
print(f"Algorithm 3.1 on the praxis dataset: {ours['efficient_seconds_eps_0.1']:.2f} s at eps 0.1, "
      f"{ours['efficient_seconds_eps_0.02']:.2f} s at eps 0.02")
ratios["dataset"] = ds
json.dump({"praxis": ours, "peers": peer, "ratios": ratios}, open(f"{d}/ik_vs_peers.json", "w"), indent=2)
PY
