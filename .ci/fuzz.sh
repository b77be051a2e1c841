#!/usr/bin/env bash
# Fuzz the .mtr loader (fuzz/fuzz_targets/from_bytes.rs) for a fixed time
# (FUZZ_SECONDS, default 60), then the camera planner
# (fuzz/fuzz_targets/planner_step.rs: Planner::new + step on embedded maps,
# PLANNER_FUZZ_SECONDS, default 45), then the C ABI
# (fuzz/fuzz_targets/capi_calls.rs: arbitrary call sequences on mtr-capi,
# CAPI_FUZZ_SECONDS, default 30), with libFuzzer via cargo-fuzz on
# nightly. Total fuzzing time stays under 2.5 minutes by default.
# Seeds: fuzz/seeds/from_bytes (committed: valid .mtr files) copied into a
# scratch corpus. A crash fails the script; turn the artifact into a
# regression test in tests/tests/format_fuzz_regressions.rs (loader) or
# tests/tests/planner_garbage.rs (planner).
# Time: first build ~2 min (libFuzzer C++), then FUZZ_SECONDS +
# PLANNER_FUZZ_SECONDS (+ ~20 s to build the second target).
set -euo pipefail
cd "$(dirname "$0")/.."
secs="${FUZZ_SECONDS:-60}"
psecs="${PLANNER_FUZZ_SECONDS:-45}"
csecs="${CAPI_FUZZ_SECONDS:-30}"

rustup toolchain list | grep -q '^nightly' || rustup toolchain install nightly --profile minimal
command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --locked

# Fresh seeds from the golden files, if any.
mkdir -p fuzz/corpus/from_bytes fuzz/corpus/planner_step fuzz/corpus/capi_calls
cp fuzz/seeds/planner_step/* fuzz/corpus/planner_step/
cp fuzz/seeds/capi_calls/* fuzz/corpus/capi_calls/
cp fuzz/seeds/from_bytes/* fuzz/corpus/from_bytes/
for f in tests/golden/*.mtr; do [ -f "$f" ] && [ "$(stat -c %s "$f")" -lt 65536 ] && cp "$f" fuzz/corpus/from_bytes/; done

cd fuzz
cargo +nightly fuzz run from_bytes corpus/from_bytes -- \
  -max_total_time="$secs" -max_len=65536 -timeout=10 -print_final_stats=1
cargo +nightly fuzz run planner_step corpus/planner_step -- \
  -max_total_time="$psecs" -max_len=4096 -timeout=10 -print_final_stats=1
cargo +nightly fuzz run capi_calls corpus/capi_calls -- \
  -max_total_time="$csecs" -max_len=4096 -timeout=10 -print_final_stats=1
