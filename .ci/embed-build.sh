#!/usr/bin/env bash
# Builds and runs examples/embed-build (a separate workspace): its build.rs
# compiles maps/bars.geojson with the mtrc library and embeds the .mtr;
# the binary loads it with mtr-runtime and prints a lookup.
# Shares the main target dir to reuse compiled dependencies (~1-3 min).
set -euo pipefail
cd "$(dirname "$0")/../examples/embed-build"
# The compiler library must come without the command-line stack.
if cargo tree -e normal,build --prefix none | awk '{print $1}' | grep -qxE 'clap|indicatif|mtr-sim|serde_json|anyhow|font8x8'; then
  echo "embed-build: the mtrc library pulls in the command-line stack:" >&2
  cargo tree -e normal,build --prefix none | awk '{print $1}' | grep -xE 'clap|indicatif|mtr-sim|serde_json|anyhow|font8x8' | sort -u >&2
  exit 1
fi
CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-../../target}" cargo run
