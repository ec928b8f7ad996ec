#!/usr/bin/env python3
"""Centre distance of touching pairs by contact label, per L/D of a sweep (the RDF's peaks, Fig. 8).

For every case directory (ar<L/D>, ar<L/D>_r<k>), the distance between the centres of each
touching pair of contacts.csv (minimum image in the periodic x/y box, positions from
packing.csv) in units of min(D, L), as the paper's RDF; replicas pooled. Printed per L/D and label:
the number of contacts and the centre of the fullest bin after a 1/4, 1/2, 1/4 smoothing, beside
the distance where that label's geometry makes the centre distance stationary:

  face-face  L            band-band  D            face-band  L/2 + R
  face-edge  L/2 + h      band-edge  R + h        edge-edge  2 h       (h = sqrt(R^2 + L^2/4))

An edge (rim point) resting on a face or a band puts the other centre at a distance along the
normal of (L/2 or R) + (L/2) cos b + R sin b for a tilt b of the resting body's axis from the
normal, largest, (L/2 or R) + h, where the resting centre lies on the normal through its contact
point; there the distance is stationary in the tilt and in the position of the contact on the
surface, and stationary values of a smooth function pile up its distribution. The modal bins
say whether the packing's distances do.

    python3 tools/contact_distances.py SWEEP_DIR [SWEEP_DIR ...] [--bin 0.02]
"""
import argparse
import csv
import json
import math
import sys
from collections import Counter, defaultdict

from contacts_csv import read_contacts
from sweep_cases import cases_by_aspect_ratio

LABELS = ["face-face", "face-band", "face-edge", "band-band", "band-edge", "edge-edge"]


def distances(case, unit):
    analysis = json.loads((case / "analysis.json").read_text())
    width_x = analysis["run"]["box_width_x_m"]
    width_y = analysis["run"]["box_width_y_m"]
    with open(case / "packing.csv", newline="") as f:
        centre = {int(r["id"]): (float(r["x"]), float(r["y"]), float(r["z"]))
                  for r in csv.DictReader(f)}
    by_label = defaultdict(list)
    for r in read_contacts(case / "contacts.csv"):
        if r["partner"] == "wall":
            continue
        a, b = centre[int(r["i"])], centre[r["j"]]
        dx, dy, dz = b[0] - a[0], b[1] - a[1], b[2] - a[2]
        dx -= width_x * round(dx / width_x)
        dy -= width_y * round(dy / width_y)
        label = r["scenario"]
        if label.startswith("band-band"):
            label = "band-band"
        by_label[label].append(math.sqrt(dx * dx + dy * dy + dz * dz) / unit)
    return by_label


def stationary(diameter, length, unit):
    radius = 0.5 * diameter
    h = math.hypot(radius, 0.5 * length)
    return {"face-face": length / unit, "band-band": diameter / unit,
            "face-band": (0.5 * length + radius) / unit, "face-edge": (0.5 * length + h) / unit,
            "band-edge": (radius + h) / unit, "edge-edge": 2.0 * h / unit}


def modal(values, width):
    counts = Counter(int(v / width) for v in values)
    smooth = {k: 0.25 * counts.get(k - 1, 0) + 0.5 * counts[k] + 0.25 * counts.get(k + 1, 0)
              for k in counts}
    return (max(smooth, key=lambda k: (smooth[k], -k)) + 0.5) * width


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweep_dirs", nargs="+")
    parser.add_argument("--bin", type=float, default=0.02, help="bin width, units of min(D, L)")
    args = parser.parse_args()
    cases = cases_by_aspect_ratio(args.sweep_dirs, "contacts.csv")
    if not cases:
        sys.exit("contact_distances: no case directory with contacts.csv")
    for aspect_ratio in sorted(cases):
        run = json.loads((cases[aspect_ratio][0] / "analysis.json").read_text())["run"]
        diameter, length = run["diameter_m"], run["length_m"]
        unit = min(diameter, length)
        pooled = defaultdict(list)
        for case in cases[aspect_ratio]:
            for label, values in distances(case, unit).items():
                pooled[label].extend(values)
        expected = stationary(diameter, length, unit)
        cells = [f"{label} {modal(pooled[label], args.bin):.3f} ({expected[label]:.3f}, "
                 f"n {len(pooled[label])})" for label in LABELS if len(pooled[label]) >= 50]
        print(f"L/D {aspect_ratio:g} ({len(cases[aspect_ratio])} replicas): modal (stationary, n): "
              + "; ".join(cells))


if __name__ == "__main__":
    main()
