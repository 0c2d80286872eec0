#!/usr/bin/env bash
# Whole-process wall time and gap of `pickopt solve` (the `auto` solver at its defaults) on the TSPLIB instances of
# ../shared/data/tsplib, against LKH-3 (issue 13's target: gap <= 0.5 %, wall time <= LKH-3's for n <= 200).
#   bash scripts/auto-vs-lkh.sh [PICKOPT] [DATA_DIR] [REPEATS]
# For each open path of open_path_optima.csv (start, free or fixed end) and each closed tour of optima.csv up to
# MAX_N nodes (default 200) it runs pickopt REPEATS times (default 5) pinned to one core when taskset exists, and prints
# the cost, the gap to the proven optimum and the least wall time. LKH-3 is not a Debian package: the LKH-3 column is the
# time recorded in open_path_optima.csv (another machine's, for open paths only) unless an `LKH` executable is on the
# PATH, which is then timed on the same closed-tour file in the same run (RUNS = 1, least of REPEATS).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
pickopt=${1:-$root/build/experiments/pickopt}
data=${2:-$root/../shared/data/tsplib}
repeats=${3:-5}
max_n=${MAX_N:-200}
[ -x "$pickopt" ] || { echo "auto-vs-lkh: no pickopt executable at $pickopt (build first)" >&2; exit 2; }
[ -f "$data/optima.csv" ] && [ -f "$data/open_path_optima.csv" ] || {
  echo "auto-vs-lkh: $data needs optima.csv and open_path_optima.csv (../shared/data/tsplib)" >&2; exit 2; }
# pin this shell (and so every command it starts) to the last core once: a taskset per run would add an exec to
# every timing
command -v taskset > /dev/null && taskset -pc "$(($(nproc) - 1))" $$ > /dev/null
lkh=$(command -v LKH || true)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

[ -n "${EPOCHREALTIME:-}" ] || { echo "auto-vs-lkh: needs bash 5 (\$EPOCHREALTIME)" >&2; exit 2; }
# least wall time (s) of $repeats runs of the command; its last standard output in $tmp/out
least_wall() {
  local best=
  for _ in $(seq "$repeats"); do
    local t0 t1  # microseconds, read without a fork (a command substitution would add one to every timing)
    t0=${EPOCHREALTIME/[.,]/}
    "$@" > "$tmp/out"
    t1=${EPOCHREALTIME/[.,]/}
    local dt=$(((10#$t1 - 10#$t0) * 1000))
    if [ -z "$best" ] || [ "$dt" -lt "$best" ]; then best=$dt; fi
  done
  awk -v ns="$best" 'BEGIN { printf "%.3f", ns / 1e9 }'
}
cost_of() { sed -n 's/^best \([0-9.]*\) .*/\1/p' "$tmp/out"; }
gap_of() { awk -v c="$1" -v o="$2" 'BEGIN { printf "%.3f", 100 * (c - o) / o }'; }

printf '%-10s %5s %-12s %12s %12s %8s %10s %10s\n' instance n route optimum pickopt "gap (%)" "wall (s)" "LKH-3 (s)"
# open paths: the LKH-3 time recorded beside Concorde's proven path length
tail -n +2 "$data/open_path_optima.csv" | while IFS=, read -r name n start end lkh_len lkh_s opt proven _; do
  [ "$proven" = yes ] && [ "$n" -le "$max_n" ] || continue
  wall=$(least_wall "$pickopt" solve --instance "$data/$name.tsp" --start "$start" --end "$end" --seed 1)
  cost=$(cost_of)
  printf '%-10s %5s %-12s %12s %12s %8s %10s %10s\n' "$name" "$n" "$start->$end" "$opt" "$cost" "$(gap_of "$cost" "$opt")" \
    "$wall" "$lkh_s (rec.)"
done
# closed tours: LKH-3 timed here when it is installed
tail -n +2 "$data/optima.csv" | while IFS=, read -r name type n opt; do
  [ "$n" -le "$max_n" ] || continue
  wall=$(least_wall "$pickopt" solve --instance "$data/$name.tsp" --seed 1)
  cost=$(cost_of)
  lkh_s=n/a
  if [ -n "$lkh" ]; then
    printf 'PROBLEM_FILE = %s\nRUNS = 1\nSEED = 1\nTRACE_LEVEL = 0\n' "$data/$name.tsp" > "$tmp/lkh.par"
    lkh_s=$(least_wall "$lkh" "$tmp/lkh.par")
  fi
  printf '%-10s %5s %-12s %12s %12s %8s %10s %10s\n' "$name" "$n" closed "$opt" "$cost" "$(gap_of "$cost" "$opt")" "$wall" "$lkh_s"
done
