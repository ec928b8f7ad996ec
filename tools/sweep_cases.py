"""Case directories of one or more sweep directories, grouped by L/D (for the tools/ scripts).

A case directory is ar<L/D> or ar<L/D>_r<k> (`cylpack sweep`'s names, docs/sweep.md). A case
name found in more than one sweep directory is taken once, from the first, so that a directory
holding copies of another's cases can be read beside it.
"""
import math
import pathlib
import re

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
