#!/usr/bin/env python3
"""How many contacts would count as face-face under an angle tolerance, for run directories.

cylpack labels a contact face-face where both faces lie within the overlap of the other body
(docs/contact_point.md); the paper's rule, |e_i . e_j| = 1, states no tolerance. This reads each
run's packing.csv (axes from the quaternions: body z rotated into the world) and contacts.csv and
prints, for tolerances of 1 to 15 degrees, the fraction of particle-particle contacts whose two
axes are within the tolerance of parallel and whose normal is within it of both axes, beside
the fraction cylpack labels face-face. Wall contacts are left out.

    python3 tools/face_face_tolerance.py RUN [RUN ...]      # e.g. /tmp/sweep1k/ar0.25*
"""
import argparse
import csv
import math
import pathlib
import sys

from contacts_csv import read_contacts

TOLERANCES_DEG = (1, 2, 5, 10, 15)


def unit_axis(qw, qx, qy, qz):
    a = (2.0 * (qx * qz + qw * qy), 2.0 * (qy * qz - qw * qx), 1.0 - 2.0 * (qx * qx + qy * qy))
    length = math.sqrt(sum(c * c for c in a))
    return tuple(c / length for c in a)


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=pathlib.Path)
    args = parser.parse_args()
    total = labelled = 0
    within = {t: 0 for t in TOLERANCES_DEG}
    for run in args.runs:
        try:
            with open(run / "packing.csv", newline="") as f:
                axes = {int(r["id"]): unit_axis(*(float(r[k]) for k in ("qw", "qx", "qy", "qz")))
                        for r in csv.DictReader(f)}
            contacts = [r for r in read_contacts(run / "contacts.csv")
                        if r["partner"] == "particle"]
        except (OSError, KeyError, ValueError) as e:
            sys.exit(f"face_face_tolerance: {run}: {e}")
        for c in contacts:
            total += 1
            labelled += c["scenario"] == "face-face"
            a_i, a_j = axes[int(c["i"])], axes[c["j"]]
            n = (float(c["nx"]), float(c["ny"]), float(c["nz"]))
            parallel, along_i, along_j = abs(dot(a_i, a_j)), abs(dot(a_i, n)), abs(dot(a_j, n))
            for t in TOLERANCES_DEG:
                cos_t = math.cos(math.radians(t))
                within[t] += parallel >= cos_t and along_i >= cos_t and along_j >= cos_t
    if total == 0:
        sys.exit("face_face_tolerance: no particle-particle contacts")
    print(f"{len(args.runs)} runs, {total} particle-particle contacts; "
          f"labelled face-face by cylpack: {labelled / total:.3f}")
    for t in TOLERANCES_DEG:
        print(f"  axes and normal within {t:2d} deg: {within[t] / total:.3f}")


if __name__ == "__main__":
    main()
