#!/usr/bin/env bash
# WebAssembly and the viewer:
#  1. build the C ABI for wasm32-unknown-unknown and the viewer's files
#     (bash web/build.sh) and print the .wasm size, raw and after
#     `wasm-opt -Oz` (binaryen); check it imports nothing, and that the
#     same build with the prove-no-panic feature (a panic handler that calls
#     a function defined nowhere) imports nothing either: no panic path;
#  2. determinism across x86-64, wasm32 and Cortex-M4F: the golden scenario
#     (mtr_runtime::scenario) run by the WebAssembly build under node, both
#     raw and wasm-opt'd, prints poses byte-identical to the native runtime
#     on tests/golden/bars.mtr and on the firmware's map, and the native
#     digest on the firmware's map equals the one the firmware check
#     (.ci/firmware.sh, QEMU mps2-an386) verifies on the Cortex-M4F;
#  3. the viewer in headless Chromium (web/test/browser.mjs): no console
#     errors, the page's golden poses equal the native ones, the live
#     simulation runs; screenshot in target/web/viewer.png.
# Installs what it needs: the wasm32 target (rustup), chromium, binaryen,
# nodejs/npm (apt), playwright-core (npm ci in web/test).
# Time: ~1.5 min (wasm build ~50 s, browser ~10 s).
set -euo pipefail
cd "$(dirname "$0")/.."

apt_install() {
  if [ "$(id -u)" = 0 ]; then apt-get update -qq && apt-get install -y --no-install-recommends "$@";
  else sudo apt-get update -qq && sudo apt-get install -y --no-install-recommends "$@"; fi
}
need=()
command -v chromium >/dev/null || need+=(chromium)
command -v wasm-opt >/dev/null || need+=(binaryen)
command -v node >/dev/null || need+=(nodejs)
command -v npm >/dev/null || need+=(npm)
[ ${#need[@]} -eq 0 ] || apt_install "${need[@]}"
rustup target add wasm32-unknown-unknown >/dev/null

out=target/web
mkdir -p "$out"

echo "-- build"
bash web/build.sh
wasm=web/pkg/mtr_capi.wasm
wasm-opt -Oz --enable-bulk-memory --enable-sign-ext --enable-nontrapping-float-to-int \
  --enable-mutable-globals "$wasm" -o "$out/mtr_capi.opt.wasm"
echo "   mtr_capi.wasm: $(stat -c %s "$wasm") bytes raw, $(stat -c %s "$out/mtr_capi.opt.wasm") bytes after wasm-opt -Oz (goal: 65536)"
# The names a module imports, space-separated (nothing for none).
imports_of() {
  node -e 'const m=new WebAssembly.Module(require("fs").readFileSync(process.argv[1])); console.log(WebAssembly.Module.imports(m).map(i=>i.name).join(" "))' "$1"
}
imports=$(imports_of "$wasm")
[ -z "$imports" ] || { echo "error: the .wasm imports $imports (it must need nothing from its host)"; exit 1; }
# No panic path: the same build with a panic handler that calls a function
# defined nowhere (feature prove-no-panic) must still import nothing, so no
# entry point of the C ABI, the runtime or the loader can reach a panic.
cargo build -q -p mtr-capi --target wasm32-unknown-unknown --profile wasm --no-default-features \
  --features prove-no-panic --target-dir target/prove-no-panic
proof=target/prove-no-panic/wasm32-unknown-unknown/wasm/mtr_capi.wasm
imports=$(imports_of "$proof")
[ -z "$imports" ] || { echo "error: a panic path is reachable in the WebAssembly build (it imports: $imports)"; exit 1; }
echo "   no panic path: the build whose panic handler calls a missing function imports nothing"

echo "-- determinism: x86-64 (native) = wasm32 (node, raw and wasm-opt'd) = Cortex-M4F (firmware digest)"
for m in tests/golden/bars.mtr firmware/data/map.mtr; do
  cargo run --release -q -p mtr-capi --example golden_poses -- "$m" 300 > "$out/native.txt"
  for w in "$wasm" "$out/mtr_capi.opt.wasm"; do
    node web/test/golden-node.mjs "$w" "$m" 300 > "$out/wasm.txt"
    cmp "$out/native.txt" "$out/wasm.txt" || { echo "error: $w: poses on $m differ from x86-64"; exit 1; }
  done
  echo "   $m: 300 poses bit-identical"
done
digest=$(cargo run --release -q -p mtr-capi --example golden_poses -- firmware/data/map.mtr 300 --digest)
grep -q "DIGEST: u32 = 0x$digest;" firmware/src/checks/planner_expected.rs \
  || { echo "error: native digest $digest is not the firmware check's (firmware/src/checks/planner_expected.rs)"; exit 1; }
echo "   digest $digest = the digest the firmware check verifies on the Cortex-M4F"

echo "-- viewer in headless Chromium"
cargo run --release -q -p mtr-capi --example golden_poses -- tests/golden/bars.mtr 300 > "$out/native.txt"
(cd web/test && npm ci --no-audit --no-fund --silent)
node web/test/browser.mjs "$out/native.txt" "$out/viewer.png"
