#!/usr/bin/env python3
"""Two sets of packings per L/D side by side: the same scalars, their difference and its z.

For a parameter study: sweep set A (e.g. at the old time step) against set B (the same L/D and
seeds at a new one). For each L/D that both sets hold and each scalar, prints the number of
packings, the two means, the difference B - A and z = (B - A) / se. Packings of one L/D scatter
by chance (their seeds), so se comes from that scatter: the pooled sample standard deviation
sigma of the packings of this L/D over every group (A, B) holding two or more,
se = sigma sqrt(1/n_A + 1/n_B). Where neither group has two packings there is no estimate, and
z is nan. |z| below about 2 means that the difference is not resolved by these packings; with
two or three packings per group sigma itself is uncertain by tens of per cent.

The scalars: packing density, mean coordination number, the same counting pairs within d_p/100
of touching, the orientational order chi, the face-edge and band-edge fractions of the contacts,
the fractions of contact forces above 2 and below 0.2 times the mean (analysis.json); the steps,
the simulated time at the end and the largest overlap relative to d_p (summary.json).

    python3 tools/sweep_difference.py A_DIR [A_DIR ...] --against B_DIR [B_DIR ...]
"""
import argparse
import json
import math
import pathlib
import sys

from sweep_cases import cases_by_aspect_ratio, pooled_std, value_at

SCALARS = [  # file, dotted key (a tuple where a part holds a dot), label, decimals
    ("analysis.json", "packing.packing_density", "density", 4),
    ("analysis.json", "coordination.mean", "<CN>", 3),
    ("analysis.json", "coordination.mean_within_gap.dp_over_100", "<CN> d_p/100", 3),
    ("analysis.json", "orientation.slab.chi", "chi", 3),
    ("analysis.json", "scenarios.face-edge", "face-edge", 3),
    ("analysis.json", "scenarios.band-edge", "band-edge", 3),
    ("analysis.json", "forces.fraction_above_2_mean", "f > 2<f>", 3),
    ("analysis.json", ("forces", "fraction_below_0.2_mean"), "f < 0.2<f>", 3),
    ("summary.json", "steps", "steps", 0),
    ("summary.json", "simulated_time", "t end (s)", 2),
    ("summary.json", "max_overlap_relative_to_equivalent_diameter", "max overlap/d_p", 4),
]


def read_documents(cases):
    """{case: {file name: parsed JSON}}, each of a case's files read once."""
    names = {file_name for file_name, *_ in SCALARS}
    return {case: {name: json.loads((case / name).read_text()) for name in names} for case in cases}


def read_values(documents, cases, file_name, key):
    values = []
    for case in cases:
        value = value_at(documents[case][file_name], key)
        if value is None:
            name = key if isinstance(key, str) else ".".join(key)
            sys.exit(f"sweep_difference: {case / file_name}: no numeric key '{name}'")
        values.append(float(value))
    return values


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("a_dirs", type=pathlib.Path, nargs="+", metavar="A_DIR")
    parser.add_argument("--against", type=pathlib.Path, nargs="+", required=True,
                        metavar="B_DIR", dest="b_dirs")
    args = parser.parse_args()

    def complete(dirs):
        by_ld = cases_by_aspect_ratio(dirs, "analysis.json")
        return {x: [c for c in cases if (c / "summary.json").is_file()] for x, cases in by_ld.items()}

    set_a, set_b = complete(args.a_dirs), complete(args.b_dirs)
    common = sorted(x for x in set_a if x in set_b and set_a[x] and set_b[x])
    if not common:
        sys.exit("sweep_difference: no L/D with analysed cases in both sets")
    print(f"A: {', '.join(map(str, args.a_dirs))}    B: {', '.join(map(str, args.b_dirs))}")
    print(f"{'L/D':>6} {'scalar':<16} {'n_A':>3} {'mean A':>10} {'n_B':>3} {'mean B':>10} "
          f"{'B - A':>10} {'z':>6}")
    for x in common:
        documents = read_documents(set_a[x] + set_b[x])
        for file_name, key, label, decimals in SCALARS:
            a = read_values(documents, set_a[x], file_name, key)
            b = read_values(documents, set_b[x], file_name, key)
            mean_a, mean_b = sum(a) / len(a), sum(b) / len(b)
            sigma, _ = pooled_std([a, b])
            se = sigma * math.sqrt(1.0 / len(a) + 1.0 / len(b))
            z = (mean_b - mean_a) / se if se > 0 else float("nan")
            f = f"10.{decimals}f"
            print(f"{x:6g} {label:<16} {len(a):3d} {mean_a:{f}} {len(b):3d} {mean_b:{f}} "
                  f"{mean_b - mean_a:{f}} {z:6.2f}")


if __name__ == "__main__":
    main()
