#!/usr/bin/env bash
# Makes the settled bed that bench/step_bench.cpp reads: 625 cylinders (L/D = 1, the paper's
# material) poured into a 50 x 50 mm periodic box, 3 s of simulated time (~35,000 steps; the bed is
# at rest well before, kinetic energy ~5e-4 m g d_p per particle). Tiled 4 x 4 by the benchmark
# (CYLPACK_BED_TILE=4) it is a 10,000-particle bed in the paper's 200 x 200 mm box.
# About 3 minutes on one core of the development machine (1.7e5 particle-steps/s at commit
# 3f68245), less with the separation cache.
#   bench/make_bed.sh [OUT_DIR] [CYLPACK_BINARY]     (defaults: /tmp/cylpack_bed625, build/cylpack)
set -euo pipefail
out=${1:-/tmp/cylpack_bed625}
binary=${2:-$(dirname "$0")/../build/cylpack}
"$binary" pour --set particles.count=625 --set box.width_x=0.05 --set box.width_y=0.05 \
    --set box.height=1.3 --set run.max_time=3.0 --set output.vtk_frames=false \
    --set output.analysis=false --set output.report=false --force --out "$out"
echo "bed in $out: CYLPACK_BED=$out CYLPACK_BED_TILE=4 build/bench/step_bench"
