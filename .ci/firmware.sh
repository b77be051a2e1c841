#!/usr/bin/env bash
# Firmware check: build firmware/ for thumbv7em-none-eabihf and run it under
# QEMU (mps2-an386, Cortex-M4F). The firmware loads firmware/data/map.mtr
# with mtr-runtime and compares lookups with firmware/src/expected.rs
# (host values; regenerate both with
#   UPDATE_GOLDEN=1 cargo test -p mtr-tests --test firmware_expected;
# UPDATE_FIRMWARE_MAP=1 instead also re-copies tests/golden/bars.mtr).
# Exit status: the firmware's (0 = all checks passed).
# Time: ~50 s first build, ~2.5 s run (QEMU under -icount).
set -euo pipefail
cd "$(dirname "$0")/.."

rustup target add thumbv7em-none-eabihf >/dev/null
if ! command -v qemu-system-arm >/dev/null; then
  if [ "$(id -u)" = 0 ]; then apt-get update -qq; apt-get install -y --no-install-recommends qemu-system-arm;
  else sudo apt-get update -qq; sudo apt-get install -y --no-install-recommends qemu-system-arm; fi
fi

# The embedded map and its expected values must match the host's runtime.
cargo test -q --release -p mtr-tests --test firmware_expected
# ... and so must the planner's golden digest.
cargo test -q --release -p mtr-tests --test planner_firmware

(cd firmware && cargo build --release)
# No panic path on the Cortex-M4F: firmware/examples/no_panic.rs calls every
# public runtime entry point on opaque inputs with a panic handler that
# calls a function defined nowhere, so it links only if no panic survives.
(cd firmware && cargo build --release -q --example no_panic) \
  || { echo "error: a panic path is reachable in the runtime (firmware/examples/no_panic.rs does not link)"; exit 1; }
echo "no panic path: firmware/examples/no_panic.rs links"
elf=firmware/target/thumbv7em-none-eabihf/release/mtr-firmware-check

# Runtime code size: a probe calling every runtime entry point once vs. the
# same harness without the runtime (both embed the same 448-byte map).
(cd firmware && cargo build --release --examples -q)
if command -v llvm-size >/dev/null; then
  ex=firmware/target/thumbv7em-none-eabihf/release/examples
  llvm-size "$elf" "$ex/size_runtime" "$ex/size_baseline"
  llvm-size -A "$ex/size_runtime" "$ex/size_baseline" | grep -E '^(\.text|\.rodata|\.data|\.bss|.*:)'
fi

# -icount shift=0: one nanosecond of virtual time per instruction, so the
# cost check's SysTick counts instructions (see firmware/src/checks/cost.rs).
timeout 120 qemu-system-arm -cpu cortex-m4 -machine mps2-an386 -nographic -icount shift=0 \
  -semihosting-config enable=on,target=native -kernel "$elf"
