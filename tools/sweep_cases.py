"""Case directories of one or more sweep directories, grouped by L/D (for the tools/ scripts).

A case directory is ar<L/D> or ar<L/D>_r<k> (`cylpack sweep`'s names, docs/sweep.md). A case
name found in more than one sweep directory is taken once, from the first, so that a directory
holding copies of another's cases can be read beside it.
"""
import csv
import gzip
import json
import math
import pathlib
import re

from contacts_csv import contact_row
from cylpack_constants import GRAVITY

CASE_NAME = re.compile(r"ar([0-9.]+)(_r[0-9]+)?")


def cases_by_aspect_ratio(sweep_dirs, required_file, lo=0.0, hi=float("inf")):
    """{L/D: [case directory, ...]} of the cases holding required_file, lo <= L/D <= hi."""
    seen, cases = set(), {}
    for sweep_dir in sweep_dirs:
        for case in sorted(pathlib.Path(sweep_dir).glob("ar*")):
            match = CASE_NAME.fullmatch(case.name)
            if not match or case.name in seen or not (case / required_file).is_file():
                continue
            aspect_ratio = float(match.group(1))
            if lo <= aspect_ratio <= hi:
                seen.add(case.name)
                cases.setdefault(aspect_ratio, []).append(case)
    return cases


def value_at(document, dotted_key):
    """The number at a dotted key of a parsed JSON document ("packing.packing_density"), or None.

    A key whose parts hold a dot themselves is given as a tuple of parts instead."""
    node = document
    parts = dotted_key.split(".") if isinstance(dotted_key, str) else dotted_key
    for part in parts:
        if not isinstance(node, dict) or part not in node:
            return None
        node = node[part]
    return node if isinstance(node, (int, float)) and not isinstance(node, bool) else None


def mean_std_se(values):
    """Mean, sample standard deviation (n - 1) and standard error of the mean; nan for n < 2."""
    n = len(values)
    mean = sum(values) / n
    if n < 2:
        return mean, float("nan"), float("nan")
    std = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1))
    return mean, std, std / math.sqrt(n)


def pooled_std(groups):
    """Pooled sample standard deviation of several groups that share one scatter: the square root
    of the summed squared deviations from each group's own mean over the summed n - 1; with its
    degrees of freedom. Groups of one value add nothing; (nan, 0) when no group has two."""
    squares, dof = 0.0, 0
    for values in groups:
        if len(values) < 2:
            continue
        mean = sum(values) / len(values)
        squares += sum((v - mean) ** 2 for v in values)
        dof += len(values) - 1
    return (math.sqrt(squares / dof) if dof else float("nan")), dof


FORCE_NETWORK = "force_network.csv.gz"
FORCE_NETWORK_HEADER = ["xi_over_dp", "zi_over_dp", "xj_over_dp", "zj_over_dp", "f_over_mg"]


def _rows(path):
    path = pathlib.Path(path)
    if not path.exists() and path.with_name(path.name + ".gz").exists():
        with gzip.open(path.with_name(path.name + ".gz"), "rt", newline="") as f:
            return list(csv.DictReader(f))
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def force_network_segments(case):
    """The force network of a case (Fig. 13): every particle-particle contact as
    (x_i, z_i, x_j, z_j, |f|) with positions in d_p and the force in particle weights m g, j at
    its minimum image in x relative to i. From the case's packing.csv and contacts.csv (or their
    .gz copies), else from its force_network.csv.gz (what tools/sweep_archive.py keeps); None
    where neither is there."""
    case = pathlib.Path(case)
    try:
        analysis = json.loads((case / "analysis.json").read_text())
        width_x = analysis["run"]["box_width_x_m"]
        dp = analysis["run"]["equivalent_diameter_m"]
    except (OSError, KeyError, ValueError):
        return None
    try:
        packing = {int(r["id"]): r for r in _rows(case / "packing.csv")}
        contacts = [contact_row(r) for r in _rows(case / "contacts.csv")]
    except (OSError, KeyError, ValueError):
        try:
            return [tuple(float(r[k]) for k in FORCE_NETWORK_HEADER)
                    for r in _rows(case / FORCE_NETWORK[:-3])]
        except (OSError, KeyError, ValueError):
            return None
    density = 2500.0
    try:
        import tomllib
        with open(case / "config.toml", "rb") as f:
            density = float(tomllib.load(f)["particles"]["density"])
    except (ImportError, OSError, ValueError, KeyError):
        pass
    weight = density * math.pi * dp ** 3 / 4.0 * GRAVITY
    segments = []
    for c in contacts:
        if c["partner"] == "wall":
            continue
        pi, pj = packing[int(c["i"])], packing[c["j"]]
        xi, zi, xj, zj = float(pi["x"]), float(pi["z"]), float(pj["x"]), float(pj["z"])
        xj -= width_x * round((xj - xi) / width_x)
        f = math.sqrt(float(c["fn"]) ** 2 + float(c["ftx"]) ** 2 + float(c["fty"]) ** 2 +
                      float(c["ftz"]) ** 2)
        segments.append((xi / dp, zi / dp, xj / dp, zj / dp, f / weight))
    return segments
