#!/bin/bash
# Reproduces every table and plot under results/ (RESULTS.md says what each is).
# About 3 hours of both cores of a 2-core machine without the IO cameras at the
# paper protocol (the first IO line alone is about 1.2 core-hours). Visibility
# numbers depend on the seed only; timings depend on the machine's load.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -p mtrc
M=./target/release/mtrc
C=reactive,var,mtr-noghost,mtr-nosearch,mtr,upper,oracle
EXT=()
for f in $(ls ../shared/maps/external/*/*.map | sort -t/ -k6); do EXT+=(--map "$f"); done
# Paper protocol (32 runs x 10,000 steps).
$M experiment fig6 --cameras $C --out results/fig6-main
$M experiment fig6 --cameras io-25,io-50 --out results/fig6-io
$M experiment fig6 --combine results/fig6-main/fig6.csv --combine results/fig6-io/fig6.csv --out results/fig6
$M experiment fig7 --combine results/fig6-main/fig6.csv --cameras mtr-noghost,mtr --out results/fig7
$M experiment maps --cameras reactive,var,mtr-noghost,oracle --out results/maps-rest
$M experiment maps --cameras mtr-nosearch,mtr,upper --out results/maps-mtr
$M experiment maps --combine results/maps-rest/maps.csv --combine results/maps-mtr/maps.csv --out results/maps-main
$M experiment fig8b --speed-ratios 1 --cameras $C --out results/fig8b-equal-speed
for r in 0.75 1.5 2; do
  $M experiment fig8b --speed-ratios $r --cameras $C --out results/fig8b-paper-$r
done
$M experiment fig8b --combine results/fig6-main/fig6.csv --combine results/fig8b-paper-0.75/fig8b.csv \
  --combine results/fig8b-equal-speed/fig8b.csv --combine results/fig8b-paper-1.5/fig8b.csv \
  --combine results/fig8b-paper-2/fig8b.csv --cameras $C --out results/fig8b-main
# Shorter runs (8 runs x 4,000 steps; the same flocks for every camera).
$M experiment maps "${EXT[@]}" --cameras $C --runs 8 --steps 4000 --out results/external-8x4000
$M experiment maps --cameras io-25 --runs 8 --steps 4000 --out results/maps-io
$M experiment fig8b --cameras $C --runs 8 --steps 4000 --out results/fig8b-8x4000
$M experiment fig8b --cameras io-25 --runs 8 --steps 4000 --out results/fig8b-io
$M experiment fig6 --cameras io-25,io-50 --runs 8 --steps 4000 --out results/fig6-io-8x4000
$M experiment fig8a --cameras reactive,var,mtr-noghost,mtr,upper,oracle --runs 8 --steps 4000 --out results/fig8a-8x4000
$M experiment fig6 --cameras mtr,upper --runs 8 --steps 10000 --out results/fig6-standoff-8
$M experiment fig6 --cameras mtr,upper --no-standoff --runs 8 --steps 10000 --out results/fig6-nostandoff
$M experiment fig6 --r-far 20 --cameras reactive,var,mtr-noghost,mtr,upper,oracle --runs 8 --steps 4000 --out results/fig6-rfar20
# Planning time of every camera in one process, one thread (run on an idle machine).
$M experiment fig6 --map maps/bars.geojson --cameras reactive,io-25,io-50,var,mtr-noghost,mtr-nosearch,mtr,upper,oracle --runs 2 --steps 500 --threads 1 --out results/bench-bars
