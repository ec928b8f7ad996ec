#!/usr/bin/env bash
# The issue's whole-pour benchmark: `cylpack pour` on its built-in default (the paper's Table 2:
# 10,000 cylinders, L/D = 1, 200 x 200 x 2000 mm box, until settled or run.max_time = 10 s), then
# wall time, steps and particle-steps per second from the run's summary.json, with the wall time
# by part of the step. Extra arguments go to `cylpack pour`, e.g. a shorter run to extrapolate
# from (the falling phase is cheaper per step than the bed, so the first 0.5 s understates the
# cost of the whole pour):
#   bench/pour_default.sh                                  # the full default case
#   bench/pour_default.sh --set run.max_time=0.5           # the first 0.5 s of it
#   CYLPACK=/work/main/build/cylpack bench/pour_default.sh --set run.max_time=0.5   # a baseline
# VTK frames, analysis and report are switched off so that only the simulation is timed.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
binary=${CYLPACK:-$here/../build/cylpack}
out=${POUR_OUT:-$(mktemp -d /tmp/cylpack_pour_default.XXXXXX)}
"$binary" pour --set output.vtk_frames=false --set output.analysis=false \
    --set output.report=false "$@" --out "$out" > "$out.log" 2>&1 || {
    tail -5 "$out.log"; exit 1; }
python3 - "$out/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"run: {sys.argv[1]}")
print(f"stopped: {s['settle_reason']} at t = {s['simulated_time']:.4g} s")
print(f"particles {s['particle_count']}, threads {s['threads']}, steps {s['steps']}, "
      f"wall {s['wall_time']:.1f} s, {s['steps_per_second']:.1f} steps/s, "
      f"{s['particle_steps_per_second']:.3e} particle-steps/s")
parts = s.get("wall_time_by_part")
if parts:
    total = sum(parts.values()) or 1.0
    print("wall time by part: " + ", ".join(f"{k} {100 * v / total:.0f} %" for k, v in parts.items()))
    print(f"mean candidate pairs {s['mean_candidate_pairs']:.0f}, "
          f"of which separated by their cached axis {s['mean_cached_separations']:.0f}")
PY
