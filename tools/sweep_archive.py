#!/usr/bin/env python3
"""Keep the finished cases of a sweep in a small directory that git can hold.

A sweep at the paper's N is hours on a few cores, longer than a machine may last; a case that only
lives in a scratch directory is lost with its machine. This copies every finished case of
SWEEP_DIR (summary.json and analysis.json complete, as `cylpack sweep` judges it) into
DEST/<case>/ with what the sweep's tables and report need and nothing large:

  config.toml, summary.json, analysis.json, log.txt   (the sweep keeps such a case as done)
  every curve CSV of `cylpack analyze` (rdf.csv, theta_z_hist.csv, stack_sizes.csv, ...)

and leaves out packing.csv, contacts.csv and particle_measures.csv (3, 8 and 2 MB at N = 10,000),
checkpoints, VTK files and the per-case report. For the L/D of --force-network (default the five
of the paper's Fig. 13) it adds force_network.csv.gz, the segments that Fig. 13 draws (centres of
each touching pair in the x-z plane, in d_p, and |f| in m g, 6 digits; ~0.5 MB), which
tools/sweep_report.py reads where the packing is absent. For the L/D of --with-packing it keeps
packing.csv and contacts.csv themselves, gzip-compressed (~5 MB a case), for analyses to come.

To go on from an archive: copy it into a sweep directory and run the sweep there; the archived
cases are kept as done (their config.toml must still match the sweep's cases, which the sweep
checks), the others run:

    cp -r results/sweep10k/. /scratch/sweep10k/
    cylpack sweep --out /scratch/sweep10k ...
    python3 tools/sweep_archive.py /scratch/sweep10k results/sweep10k

A case already in DEST is replaced only where its summary.json differs (a finished case does not
change, so a second archive of the same sweep rewrites nothing).

    python3 tools/sweep_archive.py SWEEP_DIR DEST [--force-network 0.15,0.5,1.0,2.5,5.5]
                                   [--with-packing L/D,...]
"""
import argparse
import gzip
import json
import pathlib
import shutil
import sys

from sweep_cases import (CASE_NAME, FORCE_NETWORK, FORCE_NETWORK_HEADER,
                         force_network_segments)

KEPT = ("config.toml", "summary.json", "analysis.json", "log.txt")
LEFT_OUT_CSV = ("packing.csv", "contacts.csv", "particle_measures.csv")
COMPRESSED = ("packing.csv", "contacts.csv")
FIG13 = "0.15,0.5,1.0,2.5,5.5"  # the paper's Fig. 13 (tools/sweep_report.py FORCE_SET)


def read_json(path):
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return None


def finished(case):
    """The sweep's own test (src/sweep/sweep_results.cpp): a summary that pour wrote to the end
    and an analysis with its packing block."""
    summary, analysis = read_json(case / "summary.json"), read_json(case / "analysis.json")
    return (isinstance(summary, dict) and isinstance(summary.get("settle_reason"), str) and
            "steps" in summary and isinstance(analysis, dict) and
            isinstance(analysis.get("packing"), dict) and
            "packing_density" in analysis["packing"])


def files_to_keep(case):
    names = [name for name in KEPT if (case / name).is_file()]
    names += sorted(p.name for p in case.glob("*.csv")
                    if p.is_file() and p.name not in LEFT_OUT_CSV)
    return names


def write_gzip(target, write):
    """Deterministic gzip (no name, mtime 0): the same content gives the same bytes. write(f)
    fills the open compressed stream."""
    with open(target, "wb") as out:
        with gzip.GzipFile(filename="", mode="wb", fileobj=out, mtime=0) as packed:
            write(packed)


def gzip_copy(source, target):
    with open(source, "rb") as raw:
        write_gzip(target, lambda packed: shutil.copyfileobj(raw, packed))


def write_force_network(case, target):
    """The force network of the case, gzip-compressed; nothing where the case has no packing to
    draw it from."""
    segments = force_network_segments(case)
    if segments is None:
        return
    lines = [",".join(FORCE_NETWORK_HEADER)]
    lines += [",".join(f"{v:.6g}" for v in segment) for segment in segments]
    write_gzip(target, lambda packed: packed.write(("\n".join(lines) + "\n").encode()))


def archive_case(case, target, with_packing, with_network):
    if target.exists():
        if (target / "summary.json").read_bytes() == (case / "summary.json").read_bytes():
            return "unchanged"
        shutil.rmtree(target)
    staging = target.with_name(target.name + ".partial")
    if staging.exists():
        shutil.rmtree(staging)
    staging.mkdir(parents=True)
    for name in files_to_keep(case):
        shutil.copy2(case / name, staging / name)
    if with_packing:
        for name in COMPRESSED:
            if (case / name).is_file():
                gzip_copy(case / name, staging / (name + ".gz"))
    if with_network:
        write_force_network(case, staging / FORCE_NETWORK)
    staging.rename(target)
    return "archived"


def parse_ratios(text, option):
    if not text:
        return []
    try:
        return [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise SystemExit(f"sweep_archive: {option}: not a list of numbers: {text!r}")


def listed(aspect_ratio, ratios):
    return any(abs(aspect_ratio - r) <= 1e-9 * max(1.0, r) for r in ratios)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweep_dir", type=pathlib.Path)
    parser.add_argument("dest", type=pathlib.Path)
    parser.add_argument("--force-network", default=FIG13,
                        help="comma-separated L/D given force_network.csv.gz (Fig. 13); "
                        f"default {FIG13}")
    parser.add_argument("--with-packing", default="",
                        help="comma-separated L/D whose packing.csv and contacts.csv are kept (gzip)")
    args = parser.parse_args(argv)
    if not args.sweep_dir.is_dir():
        raise SystemExit(f"sweep_archive: {args.sweep_dir}: not a directory")
    full = parse_ratios(args.with_packing, "--with-packing")
    network = parse_ratios(args.force_network, "--force-network")
    counts = {"archived": 0, "unchanged": 0, "unfinished": 0}
    for case in sorted(args.sweep_dir.glob("ar*")):
        match = CASE_NAME.fullmatch(case.name)
        if not match or not case.is_dir():
            continue
        if not finished(case):
            counts["unfinished"] += 1
            print(f"sweep_archive: {case.name}: not finished, left out")
            continue
        aspect_ratio = float(match.group(1))
        state = archive_case(case, args.dest / case.name, listed(aspect_ratio, full),
                             listed(aspect_ratio, network))
        counts[state] += 1
        print(f"sweep_archive: {case.name}: {state}")
    print(f"sweep_archive: {counts['archived']} archived, {counts['unchanged']} unchanged, "
          f"{counts['unfinished']} not finished, into {args.dest}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
