#!/usr/bin/env bash
# Coverage-guided fuzzing (cargo fuzz / libFuzzer, on the stable toolchain: no sanitizer)
# of every parser of user input: urdf, config (TOML run configs and env key=value pairs),
# hdf5 (the dataset reader), csv (run records, pitch targets, the number tables of
# `robot fk --input` and `env replay --actions`), weights (safetensors model
# folders). Seeds: fuzz/seeds/<target>/ (valid files and known-bad cases; urdf also takes
# the URDF test corpus and the bundled robots); new inputs go to fuzz/corpus/<target>/,
# crashes to fuzz/artifacts/<target>/. Each finding gets a regression test in the crate
# that owns the parser.
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET ...]   (default 60 s, all targets)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then targets=(urdf config hdf5 csv weights); fi
command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz
cd fuzz
cargo fuzz build -s none -O
for t in "${targets[@]}"; do
  mkdir -p "corpus/$t"
  seeds=("seeds/$t")
  if [ "$t" = urdf ]; then
    seeds=(../crates/praxis-robot/tests/fixtures/urdf_corpus ../crates/praxis-robot/src/bundled)
  fi
  echo "== $t: ${seconds} s"
  # -rss_limit_mb: an input that makes a parser allocate without bound is a finding too.
  cargo fuzz run -s none -O "$t" "corpus/$t" "${seeds[@]}" -- \
    -max_total_time="$seconds" -rss_limit_mb=1024 -max_len=65536 -print_final_stats=1 2>&1 \
    | grep -E "^(#[0-9]+ +DONE|stat::number_of_executed_units|stat::peak_rss_mb|==[0-9]+== ERROR|SUMMARY|artifact_prefix|Test unit written)" || true
done
