#!/usr/bin/env python3
"""Growth of the mean contact force with depth (Fig. 13's "force gradient"), per L/D of a sweep.

For each case, the rows of force_profile.csv (mean contact force per horizontal layer, all
inter-particle contacts) whose layer centre lies in the analysis slab (analysis.json "packing":
slab_bottom_m to slab_top_m) are fitted by least squares with a straight line of the mean force,
in units of one particle's weight m g, against the depth below the slab top, in units of d_p. The
slope is printed per L/D as the replicas' mean and sample standard deviation. In a bed that
carries its weight without walls (periodic sides), the force per contact grows linearly with
depth; the slope says how fast, so a steeper one at equal weight is what the paper calls a larger
force gradient.

    python3 tools/force_gradient.py SWEEP_DIR [SWEEP_DIR ...]
"""
import argparse
import csv
import json
import sys

from sweep_cases import cases_by_aspect_ratio, mean_std_se


def slope(case):
    analysis = json.loads((case / "analysis.json").read_text())
    weight = analysis["run"]["particle_weight_N"]
    diameter = analysis["run"]["equivalent_diameter_m"]
    bottom, top = analysis["packing"]["slab_bottom_m"], analysis["packing"]["slab_top_m"]
    with open(case / "force_profile.csv", newline="") as f:
        rows = [r for r in csv.DictReader(f)
                if bottom <= float(r["z_centre_m"]) <= top and int(r["contact_count"]) > 0]
    if len(rows) < 2:
        sys.exit(f"force_gradient: {case}: fewer than two profile layers in the slab")
    x = [(top - float(r["z_centre_m"])) / diameter for r in rows]
    y = [float(r["mean_force_N"]) / weight for r in rows]
    mx, my = sum(x) / len(x), sum(y) / len(y)
    return sum((a - mx) * (b - my) for a, b in zip(x, y)) / sum((a - mx) ** 2 for a in x)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweep_dirs", nargs="+")
    args = parser.parse_args()
    cases = cases_by_aspect_ratio(args.sweep_dirs, "force_profile.csv")
    if not cases:
        sys.exit("force_gradient: no case directory with force_profile.csv")
    print(f"{'L/D':>6} {'n':>3} {'slope (m g per d_p)':>20} {'std':>7}")
    for aspect_ratio in sorted(cases):
        slopes = [slope(case) for case in cases[aspect_ratio]]
        mean, std, _ = mean_std_se(slopes)
        print(f"{aspect_ratio:6g} {len(slopes):3d} {mean:20.4f} {std:7.4f}")


if __name__ == "__main__":
    main()
