#!/bin/bash
# Reproduces every table and plot under results/ (RESULTS.md says what each is).
# About 2.5 hours of both cores of a 2-core machine (Fig. 8a and
# the IO cameras at the paper protocol are most of it). Visibility numbers depend on the seed only; timings
# depend on the machine's load.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -p mtrc
M=./target/release/mtrc
C=reactive,var,mtr-noghost,mtr,upper
$M experiment fig6 --cameras $C --out results/fig6-main
$M experiment fig6 --cameras io-25,io-50 --out results/fig6-io
$M experiment fig6 --combine results/fig6-main/fig6.csv --combine results/fig6-io/fig6.csv --out results/fig6
$M experiment fig6 --cameras io-25,io-50 --runs 8 --steps 4000 --threads 1 --out results/fig6-io-8x4000
$M experiment fig6 --cameras $C --runs 8 --steps 4000 --out results/fig6-8x4000
$M experiment fig6 --combine results/fig6-8x4000/fig6.csv --combine results/fig6-io-8x4000/fig6.csv --out results/fig6-paired
$M experiment fig7 --combine results/fig6-main/fig6.csv --cameras mtr-noghost,mtr --out results/fig7
$M experiment fig6 --cameras mtr,upper --runs 8 --steps 10000 --out results/fig6-standoff-8
$M experiment fig6 --cameras mtr,upper --no-standoff --runs 8 --steps 10000 --out results/fig6-nostandoff
$M experiment fig6 --r-far 20 --cameras $C --runs 8 --steps 4000 --out results/fig6-rfar20
$M experiment maps --cameras $C --out results/maps-main
$M experiment maps --cameras io-25 --runs 8 --steps 4000 --out results/maps-io
$M experiment maps --cameras $C --runs 8 --steps 4000 --out results/maps-8x4000
$M experiment maps --combine results/maps-8x4000/maps.csv --combine results/maps-io/maps.csv --out results/maps-paired
$M experiment fig8b --cameras $C --out results/fig8b-main
$M experiment fig8b --cameras io-25 --runs 8 --steps 4000 --out results/fig8b-io
$M experiment fig8b --cameras $C --runs 8 --steps 4000 --out results/fig8b-8x4000
$M experiment fig8b --combine results/fig8b-8x4000/fig8b.csv --combine results/fig8b-io/fig8b.csv --out results/fig8b-paired
$M experiment fig8a --cameras $C --out results/fig8a-main
# Planning time of all seven cameras in one process, one thread (run on an idle machine).
$M experiment fig6 --map maps/bars.geojson --runs 2 --steps 500 --threads 1 --out results/bench-bars
