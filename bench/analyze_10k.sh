#!/usr/bin/env bash
# Times `cylpack analyze` (and, with --report, `cylpack report`) on a synthetic 10,000-particle
# run directory (bench/synthetic_packing.py): median wall time of 5 runs.
# Usage: bench/analyze_10k.sh [--report] [BUILD_DIR]   (BUILD_DIR defaults to build)
set -euo pipefail
report=false
if [[ "${1:-}" == "--report" ]]; then report=true; shift; fi
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
python3 "$root/bench/synthetic_packing.py" "$dir/run" "$build/cylpack"
median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
time_it() {
    local start=$EPOCHREALTIME
    "$@" > /dev/null 2>&1
    awk -v a="$start" -v b="$EPOCHREALTIME" 'BEGIN {printf "%.3f\n", b - a}'
}
times=$(for _ in 1 2 3 4 5; do time_it "$build/cylpack" analyze "$dir/run"; done)
echo "cylpack analyze, 10,000 particles: median $(echo "$times" | median) s of 5 ($(echo $times))"
if $report; then
    times=$(for _ in 1 2 3; do time_it "$build/cylpack" report "$dir/run"; done)
    echo "cylpack report, 10,000 particles: median $(echo "$times" | median) s of 3 ($(echo $times))"
fi
