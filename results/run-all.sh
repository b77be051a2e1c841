#!/bin/bash
# Reproduces every table and plot under results/ (RESULTS.md says what each is).
# The cameras are run in two groups that face the same flocks: those that do
# not search (reactive, var, mtr-nosearch, oracle: the "-rest" folders) and
# those that do (mtr-noghost, mtr, upper: the "-search" folders); --combine
# joins them. About 6 hours of both cores of a 2-core machine without the IO
# cameras at the paper protocol (the first IO line alone is about 1.2
# core-hours). Visibility numbers depend on the seed only; timings depend on
# the machine's load.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -p mtrc
M=./target/release/mtrc
R=reactive,var,mtr-nosearch,oracle
S=mtr-noghost,mtr,upper
EXT=()
for f in $(ls ../shared/maps/external/*/*.map | sort -t/ -k6); do EXT+=(--map "$f"); done
# Paper protocol (32 runs x 10,000 steps).
$M experiment fig6 --cameras $R --out results/fig6-rest
$M experiment fig6 --cameras $S --out results/fig6-search
$M experiment fig6 --cameras io-25,io-50 --out results/fig6-io
$M experiment fig6 --combine results/fig6-rest/fig6.csv --combine results/fig6-search/fig6.csv \
  --combine results/fig6-io/fig6.csv --out results/fig6
$M experiment fig7 --combine results/fig6-search/fig6.csv --cameras mtr-noghost,mtr --out results/fig7
$M experiment maps --cameras $R --out results/maps-rest-all
$M experiment maps --cameras $S --out results/maps-search
$M experiment maps --combine results/maps-rest-all/maps.csv --combine results/maps-search/maps.csv --out results/maps-main
$M experiment fig8b --cameras $R --out results/fig8b-rest-paper
FIG8B=(--combine results/fig8b-rest-paper/fig8b.csv --combine results/fig6-search/fig6.csv)
for r in 1 0.75 1.5 2 1.25 1.75; do
  $M experiment fig8b --speed-ratios $r --cameras $S --out results/fig8b-search-$r
  FIG8B+=(--combine results/fig8b-search-$r/fig8b.csv)
done
$M experiment fig8b "${FIG8B[@]}" --out results/fig8b-main
# Shorter runs (8 runs x 4,000 steps; the same flocks for every camera).
$M experiment maps "${EXT[@]}" --cameras $R --runs 8 --steps 4000 --out results/external-rest-8x4000
$M experiment maps "${EXT[@]}" --cameras $S --runs 8 --steps 4000 --out results/external-search-8x4000
$M experiment maps --combine results/external-rest-8x4000/maps.csv --combine results/external-search-8x4000/maps.csv --out results/external-8x4000
$M experiment maps --cameras io-25 --runs 8 --steps 4000 --out results/maps-io
$M experiment fig8b --cameras $R --runs 8 --steps 4000 --out results/fig8b-rest-8x4000
$M experiment fig8b --cameras $S --runs 8 --steps 4000 --out results/fig8b-search-8x4000
$M experiment fig8b --combine results/fig8b-rest-8x4000/fig8b.csv --combine results/fig8b-search-8x4000/fig8b.csv --out results/fig8b-8x4000
$M experiment fig8b --cameras io-25 --runs 8 --steps 4000 --out results/fig8b-io
$M experiment fig8b --combine results/fig8b-8x4000/fig8b.csv --combine results/fig8b-io/fig8b.csv --out results/fig8b-paired
$M experiment fig6 --cameras io-25,io-50 --runs 8 --steps 4000 --out results/fig6-io-8x4000
# Fig. 8a at the paper protocol, in pieces (--targets runs some points of the
# sweep on the very flocks of the whole sweep), joined with Fig. 6's
# 50-target rows (the same flocks).
# The oracle at 80-100 targets (about another hour) is taken from the
# 8 x 4,000 runs further down.
F8A=(--combine results/fig6-rest/fig6.csv --combine results/fig6-search/fig6.csv)
for p in a:10,20,30,40 b:60,70 c:80,90,100; do
  $M experiment fig8a --targets ${p#*:} --cameras $S --out results/fig8a-search-paper-${p%%:*}
  F8A+=(--combine results/fig8a-search-paper-${p%%:*}/fig8a.csv)
done
for p in a:10,20,30,40 b:60,70; do
  $M experiment fig8a --targets ${p#*:} --cameras oracle --out results/fig8a-rest-paper-o${p%%:*}
  F8A+=(--combine results/fig8a-rest-paper-o${p%%:*}/fig8a.csv)
done
$M experiment fig8a --targets 10,20,30,40,60,70,80,90,100 --cameras reactive,var --out results/fig8a-rest-paper-rv
$M experiment fig8a --cameras reactive,var,oracle --runs 8 --steps 4000 --out results/fig8a-rest-8x4000
$M experiment fig8a --combine results/fig8a-rest-8x4000/fig8a.csv --cameras oracle --targets 80,90,100 --out results/fig8a-oracle-8x4000
$M experiment fig8a "${F8A[@]}" --combine results/fig8a-rest-paper-rv/fig8a.csv \
  --combine results/fig8a-oracle-8x4000/fig8a.csv \
  --cameras reactive,var,mtr-noghost,mtr,upper,oracle --out results/fig8a-main
$M experiment fig8a --cameras $S --runs 8 --steps 4000 --out results/fig8a-search-8x4000
$M experiment fig8a --combine results/fig8a-rest-8x4000/fig8a.csv --combine results/fig8a-search-8x4000/fig8a.csv --out results/fig8a-8x4000
$M experiment fig6 --cameras mtr,upper --runs 8 --steps 10000 --out results/fig6-standoff-8
$M experiment fig6 --cameras mtr,upper --no-standoff --runs 8 --steps 10000 --out results/fig6-nostandoff
$M experiment fig6 --r-far 20 --cameras reactive,var,oracle --runs 8 --steps 4000 --out results/fig6-rfar20-rest
$M experiment fig6 --r-far 20 --cameras $S --runs 8 --steps 4000 --out results/fig6-rfar20-search
$M experiment fig6 --combine results/fig6-rfar20-rest/fig6.csv --combine results/fig6-rfar20-search/fig6.csv --out results/fig6-rfar20
# Planning time of every camera in one process, one thread (run on an idle machine).
$M experiment fig6 --map maps/bars.geojson --cameras reactive,io-25,io-50,var,mtr-noghost,mtr-nosearch,mtr,upper,oracle --runs 2 --steps 500 --threads 1 --out results/bench-bars
