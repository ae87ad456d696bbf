#!/usr/bin/env bash
# The viewer end to end (docs/viewer.md): what CI leaves out, because Rerun's SDK adds
# about ten minutes of build on the 2-core machine. Builds praxis with `--features viewer`,
# lints and tests the Rust recorder, runs the Python viewer tests against that binary (its
# .rrd files read back with Rerun's own dataframe API), then opens the web viewer in
# headless Chromium and checks that it shows the robot for a reach, a push and a pitch.
#
#   scripts/test_viewer.sh          # all of it
#   scripts/test_viewer.sh --docs   # and write the screenshots to docs/figures/viewer_*.png
#
# Its peers (rerun-sdk with datafusion, Playwright, Pillow) go into target/viewer-venv;
# Chromium is Debian's (installed here when missing). Exit 77: no WebGL in this Chromium,
# the screenshot check skipped (everything before it passed).
set -euo pipefail
cd "$(dirname "$0")/.."

venv=target/viewer-venv
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --upgrade pip
fi
"$venv/bin/pip" install --quiet numpy gymnasium h5py pytest "rerun-sdk[datafusion]==0.36.3" playwright pillow

echo "== praxis with the viewer: build, lint, Rust tests"
cargo build -p praxis --features viewer --locked
cargo clippy -p praxis-viewer -p praxis --features praxis/viewer --all-targets --locked -- -D warnings
cargo test -p praxis-viewer --features rerun --locked
cargo test -p praxis --features viewer --locked --test env_cmd

echo "== the Python viewer tests against that binary"
MATURIN_PEP517_ARGS="--profile dev" "$venv/bin/pip" install --quiet ./python
PRAXIS_BIN="$PWD/target/debug/praxis" "$venv/bin/python" -m pytest -q -rs python/tests/test_viewer.py

echo "== Rerun's web viewer in headless Chromium"
if ! command -v chromium >/dev/null 2>&1; then
  echo "installing Debian's chromium"
  apt-get install -y -q chromium >/dev/null
fi
"$venv/bin/python" scripts/viewer_screenshot.py --praxis target/debug/praxis --out target/viewer-shots "$@"
