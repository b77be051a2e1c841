#!/usr/bin/env bash
# Build the viewer's generated files (both gitignored):
#   web/pkg/mtr_capi.wasm  the C ABI (mtr-capi) for wasm32-unknown-unknown
#   web/maps/*.mtr         the bundled maps (the committed tests/golden/*.mtr,
#                          compiled by mtrc from maps/), and maps/index.json
# Then serve web/ with any static file server:
#   python3 -m http.server -d web 8000   ->  http://127.0.0.1:8000/
set -euo pipefail
cd "$(dirname "$0")/.."
rustup target list --installed 2>/dev/null | grep -q '^wasm32-unknown-unknown$' || rustup target add wasm32-unknown-unknown
cargo build -q -p mtr-capi --target wasm32-unknown-unknown --profile wasm --no-default-features
mkdir -p web/pkg web/maps
cp target/wasm32-unknown-unknown/wasm/mtr_capi.wasm web/pkg/mtr_capi.wasm
names=()
for m in disc bars islands rss; do
  cp "tests/golden/$m.mtr" "web/maps/$m.mtr"
  names+=("\"$m\"")
done
(IFS=,; echo "[${names[*]}]") > web/maps/index.json
echo "web/pkg/mtr_capi.wasm: $(stat -c %s web/pkg/mtr_capi.wasm) bytes; maps: ${names[*]}"
