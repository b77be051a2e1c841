#!/usr/bin/env bash
# C ABI checks (mtr-capi):
#  1. the committed header mtr-capi/include/mtr.h equals what cbindgen
#     generates from the sources now;
#  2. the C and C++ examples build with -Wall -Wextra -Werror against the
#     host staticlib (and the C one against the cdylib);
#  3. both run the golden scenario on tests/golden/bars.mtr under valgrind
#     (no errors, no leaks) and print poses byte-identical to the native
#     Rust runtime's (cargo run -p mtr-capi --example golden_poses);
#  4. the staticlib builds for thumbv7em-none-eabihf (C firmware).
# Installs what it needs: valgrind and a C/C++ compiler (apt), cbindgen
# (cargo install --locked, pinned: the header text depends on its version).
# Time: ~1 min after the workspace build (cbindgen install ~1 min once).
set -euo pipefail
cd "$(dirname "$0")/.."
CBINDGEN_VERSION=0.29.4

apt_install() {
  if [ "$(id -u)" = 0 ]; then apt-get update -qq && apt-get install -y --no-install-recommends "$@";
  else sudo apt-get update -qq && sudo apt-get install -y --no-install-recommends "$@"; fi
}
need=()
command -v valgrind >/dev/null || need+=(valgrind)
command -v cc >/dev/null || need+=(gcc libc6-dev)
command -v c++ >/dev/null || need+=(g++)
[ ${#need[@]} -eq 0 ] || apt_install "${need[@]}"
if ! cbindgen --version 2>/dev/null | grep -q " $CBINDGEN_VERSION\$"; then
  cargo install --locked --quiet cbindgen --version "$CBINDGEN_VERSION"
fi
rustup target add thumbv7em-none-eabihf >/dev/null

out=target/capi
mkdir -p "$out"

echo "-- header is current"
(cd mtr-capi && cbindgen --quiet --config cbindgen.toml --crate mtr-capi --output "../$out/mtr.h")
if ! diff -u mtr-capi/include/mtr.h "$out/mtr.h"; then
  echo "error: mtr-capi/include/mtr.h is stale; regenerate it with:"
  echo "  (cd mtr-capi && cbindgen --config cbindgen.toml --crate mtr-capi --output include/mtr.h)"
  exit 1
fi

echo "-- C and C++ examples"
cargo build --release -q -p mtr-capi
libs="-lpthread -ldl -lm"
cc -std=c99 -Wall -Wextra -Werror -I mtr-capi/include mtr-capi/examples/follow.c \
  target/release/libmtr_capi.a $libs -o "$out/follow"
c++ -std=c++17 -Wall -Wextra -Werror -I mtr-capi/include mtr-capi/examples/follow.cpp \
  target/release/libmtr_capi.a $libs -o "$out/follow_cpp"
cc -std=c99 -Wall -Wextra -Werror -I mtr-capi/include mtr-capi/examples/follow.c \
  -L target/release -lmtr_capi -Wl,-rpath,"$PWD/target/release" -o "$out/follow_so"

echo "-- poses: native runtime vs C, C++ (under valgrind) and the cdylib"
cargo run --release -q -p mtr-capi --example golden_poses -- tests/golden/bars.mtr 300 > "$out/native.txt"
vg="valgrind -q --error-exitcode=3 --leak-check=full --errors-for-leak-kinds=all"
$vg "$out/follow" tests/golden/bars.mtr 300 > "$out/c.txt"
$vg "$out/follow_cpp" tests/golden/bars.mtr 300 > "$out/cpp.txt"
"$out/follow_so" tests/golden/bars.mtr 300 > "$out/so.txt"
for f in c cpp so; do
  cmp "$out/native.txt" "$out/$f.txt" || { echo "error: $f poses differ from the native runtime's"; exit 1; }
done
echo "   $(wc -l < "$out/native.txt") poses bit-identical (C, C++, cdylib), valgrind clean"

echo "-- staticlib for thumbv7em-none-eabihf"
cargo build --release -q -p mtr-capi --target thumbv7em-none-eabihf --no-default-features 2>&1 \
  | grep -v 'dropping unsupported crate type `cdylib`' || true
test -s target/thumbv7em-none-eabihf/release/libmtr_capi.a
ls -l target/thumbv7em-none-eabihf/release/libmtr_capi.a
