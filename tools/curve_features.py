#!/usr/bin/env python3
"""Mean, spread and local shape of one scalar against L/D over a sweep's replicas.

Reads analysis.json of every case directory ar<L/D> or ar<L/D>_r<k> in the given sweep
directories (a case name found in more than one directory is read once, from the first), and
prints per L/D the number of replicas n, the mean, the sample standard deviation and the
standard error of the mean (std / sqrt(n)). Then, for each L/D with a neighbour on both sides,
its departure from the straight line through its two neighbours' means,

    dev_k = m_k - (w_a m_a + w_b m_b),  w_a = (x_b - x_k) / (x_b - x_a),  w_b = 1 - w_a,

with its standard error sqrt(se_k^2 + w_a^2 se_a^2 + w_b^2 se_b^2) (independent replicas) and
z = dev / se. A cusp (a local dip) is dev < 0, a peak dev > 0; |z| below about 2 does not
resolve either. With --pooled every L/D's standard error is sigma / sqrt(n), sigma the pooled
standard deviation of one packing over all L/D with two or more replicas (the scatter taken as
the same along the curve), so that L/D of one packing get one too and pairs do not lean on their
own two-value spread. With a handful of replicas the standard errors are themselves uncertain (the
95 % half-width of a mean of 6 is 2.6 se, Student's t with 5 degrees of freedom).

    python3 tools/curve_features.py SWEEP_DIR [SWEEP_DIR ...] [--key packing.packing_density]
        [--from 0.8] [--to 1.3] [--pooled]
"""
import argparse
import json
import math
import pathlib
import sys

from sweep_cases import cases_by_aspect_ratio, mean_std_se, pooled_std, value_at


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweep_dirs", type=pathlib.Path, nargs="+")
    parser.add_argument("--key", default="packing.packing_density",
                        help="dotted key of analysis.json (default packing.packing_density)")
    parser.add_argument("--from", dest="lo", type=float, default=0.0)
    parser.add_argument("--to", dest="hi", type=float, default=100.0)
    parser.add_argument("--pooled", action="store_true",
                        help="standard errors from the pooled scatter of one packing")
    args = parser.parse_args()

    values = {}
    cases = cases_by_aspect_ratio(args.sweep_dirs, "analysis.json", args.lo, args.hi)
    for aspect_ratio, directories in cases.items():
        for case in directories:
            path = case / "analysis.json"
            value = value_at(json.loads(path.read_text()), args.key)
            if value is None:
                sys.exit(f"curve_features: {path}: no numeric key '{args.key}'")
            values.setdefault(aspect_ratio, []).append(float(value))
    if not values:
        sys.exit("curve_features: no case directory with analysis.json in "
                 + ", ".join(str(d) for d in args.sweep_dirs))

    xs = sorted(values)
    stats = {x: mean_std_se(values[x]) for x in xs}
    print(f"{args.key} against L/D")
    if args.pooled:
        sigma, dof = pooled_std(values[x] for x in xs)
        if dof == 0:
            sys.exit("curve_features: --pooled needs an L/D with two or more replicas")
        print(f"pooled standard deviation of one packing {sigma:.5f} ({dof} degrees of freedom); "
              "se = that / sqrt(n)")
        stats = {x: (m, s, sigma / math.sqrt(len(values[x]))) for x, (m, s, _) in stats.items()}
    print(f"{'L/D':>6} {'n':>3} {'mean':>9} {'std':>9} {'se':>9}")
    for x in xs:
        mean, std, se = stats[x]
        print(f"{x:6g} {len(values[x]):3d} {mean:9.5f} {std:9.5f} {se:9.5f}")
    print("departure from the line through the neighbours (dev < 0: a dip; |z| < 2: unresolved)")
    print(f"{'L/D':>6} {'dev':>9} {'se':>9} {'z':>6}")
    for a, k, b in zip(xs, xs[1:], xs[2:]):
        w_a = (b - k) / (b - a)
        w_b = 1.0 - w_a
        dev = stats[k][0] - (w_a * stats[a][0] + w_b * stats[b][0])
        se = math.sqrt(stats[k][2] ** 2 + (w_a * stats[a][2]) ** 2 + (w_b * stats[b][2]) ** 2)
        z = dev / se if se > 0 else float("nan")
        print(f"{k:6g} {dev:9.5f} {se:9.5f} {z:6.2f}")


if __name__ == "__main__":
    main()
