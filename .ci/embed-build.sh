#!/usr/bin/env bash
# Builds and runs examples/embed-build (a separate workspace): its build.rs
# compiles maps/bars.geojson with the mtrc library and embeds the .mtr;
# the binary loads it with mtr-runtime and prints a lookup.
# Shares the main target dir to reuse compiled dependencies (~1-3 min).
set -euo pipefail
cd "$(dirname "$0")/../examples/embed-build"
CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-../../target}" cargo run
