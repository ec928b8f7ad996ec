"""The regression packing's reference: ten seeds of one small pour, measured once.

Pours 300 cylinders of the paper's Table 2 (L/D = 1) into a 6.5 d_p x 6.5 d_p periodic box, so that
the bed stands about 9 d_p high and the slab where density, <CN> and the contact scenarios are
measured (2 d_p above the floor to 2 d_p below H_max) is about 5 d_p thick, once for each of
SEEDS, and writes each quantity's ten values, their mean and standard deviation (and, for a
scenario fraction, its counting noise) to tests/regression/packing300.json, with the overrides,
the resolved settings, the command, the date and the binary's source revision.
tests/tools/test_regression_packing.py pours one further seed and checks it against that mean,
within TOLERANCE_STDS times tolerance_scale.

The reference is remade only in a commit that names the issue that changed the physics on purpose:

    python3 tools/regression_reference.py --binary build/cylpack

from a committed tree (a binary whose revision ends in -dirty is refused: its reference could not
be traced to a source). Ten pours take about 45 s of CPU in Release. Python 3 standard library only.
"""
import argparse
import datetime
import json
import math
import os
import pathlib
import resource
import statistics
import subprocess
import sys
import tempfile
import time

try:
    import tomllib  # Python >= 3.11
except ImportError:
    tomllib = None

ROOT = pathlib.Path(__file__).resolve().parents[1]
REFERENCE = ROOT / "tests" / "regression" / "packing300.json"

SEEDS = list(range(1, 11))
# Everything else is the default: the paper's Table 2 at L/D = 1. box.height 0.25 m is the
# lowest round height where random insertion places all 300 (0.15 m places 238); run.max_time
# bounds a pour that no longer settles (these settle by 0.8 s); the VTK output is not analysed.
OVERRIDES = [
    "particles.count=300",
    "box.width_x=0.065",
    "box.width_y=0.065",
    "box.height=0.25",
    "run.max_time=3.0",
    "output.vtk_frames=false",
    "output.surface_mesh=false",
]
# The quantities, by their analysis.json key: packing density and <CN> of the slab, and the
# fraction of each contact scenario among the contacts whose point lies in the slab.
QUANTITIES = [
    "packing.packing_density",
    "coordination.mean",
    "scenarios.face-face",
    "scenarios.face-band",
    "scenarios.face-edge",
    "scenarios.band-band",
    "scenarios.band-band-parallel",
    "scenarios.band-band-skewed",
    "scenarios.band-edge",
    "scenarios.edge-edge",
]
# A scenario fraction whose reference mean is below this is too rare for a standard deviation of
# ten seeds to mean much (a handful of contacts, often none): the test checks only that it stays
# below RARE_LIMIT.
MIN_FRACTION = 0.01
RARE_LIMIT = 0.03
TOLERANCE_STDS = 4.0
# The scale the tolerance is a multiple of. A scenario fraction among the slab's ~500 contacts
# scatters from seed to seed by about its counting noise, sqrt(p (1 - p) / N) with N the mean
# number of slab contacts (over seeds 1-40 each fraction's std is 0.76 to 1.09 times it), and the
# std of ten seeds can fall well below that by chance: seeds 1-10 give edge-edge 0.0063, 0.62 of
# its 0.0103, and 2 of seeds 11-40 lie beyond 4 x 0.0063 (seed 11 at 6.1; measured with
# `--seeds 11-40 --out /tmp/seeds11-40.json`). So a fraction's scale is the larger of the two.
# Density and <CN> have no such floor: their scale is the seeds' std.


def tolerance_scale(quantity):
    """The std that TOLERANCE_STDS multiplies, for one entry of the reference's quantities."""
    return max(quantity["std"], quantity.get("binomial_std", 0.0))

NOTE = ("Remade only in a commit that names the issue that changed the physics on purpose, by "
        "`python3 tools/regression_reference.py --binary build/cylpack` from a committed tree; "
        "tests/tools/test_regression_packing.py checks one further seed against each mean within "
        "%g standard deviations (for a scenario fraction, the larger of its std and binomial_std; "
        "one with a mean below %g only against %g)." % (TOLERANCE_STDS, MIN_FRACTION, RARE_LIMIT))


def is_fraction(name):
    return name.startswith("scenarios.")


def is_rare(name, mean):
    """Whether the test checks `name` only against RARE_LIMIT rather than the scatter."""
    return is_fraction(name) and mean < MIN_FRACTION


def binomial_std(fraction, contacts):
    """Counting noise of a fraction of `contacts` contacts (mean over the seeds)."""
    return math.sqrt(fraction * (1.0 - fraction) / contacts)


def lookup(analysis, name):
    """analysis.json's value at a dotted key; the first part is the table, the rest the key."""
    table, key = name.split(".", 1)
    return analysis[table][key]


def pour_command(binary, seed, out_dir):
    command = [str(binary), "pour", "--seed", str(seed), "--threads", "1"]
    for override in OVERRIDES:
        command += ["--set", override]
    return command + ["--no-report", "--out", str(out_dir)]


def pour(binary, seed, out_dir):
    """Runs one pour into out_dir and returns its quantities and how it ran.

    Raises RuntimeError when the pour fails or does not settle.
    """
    env = dict(os.environ, OMP_WAIT_POLICY="passive")
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.monotonic()
    done = subprocess.run(pour_command(binary, seed, out_dir), capture_output=True, text=True,
                          env=env)
    wall = time.monotonic() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        raise RuntimeError("seed %d: cylpack pour exited with %d:\n%s" %
                           (seed, done.returncode, done.stderr[-3000:]))
    out_dir = pathlib.Path(out_dir)
    summary = json.loads((out_dir / "summary.json").read_text())
    analysis = json.loads((out_dir / "analysis.json").read_text())
    run = {
        "seed": seed,
        "settle_reason": summary["settle_reason"],
        "steps": summary["steps"],
        "simulated_time_s": summary["simulated_time"],
        "wall_s": round(wall, 2),
        "cpu_s": round((after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime), 2),
        "slab_m": [analysis["packing"]["slab_bottom_m"], analysis["packing"]["slab_top_m"]],
        "particles_in_slab": analysis["packing"]["particles_in_slab"],
        "slab_contacts": analysis["scenarios"]["total_contacts"],
    }
    values = {name: lookup(analysis, name) for name in QUANTITIES}
    return values, run


def settings(config_path):
    """The run's resolved config.toml as {"table.key": value}, less the seed and output directory
    (which differ between seeds); None without tomllib."""
    if tomllib is None:
        return None
    with open(config_path, "rb") as f:
        config = tomllib.load(f)
    flat = {"%s.%s" % (table, key): value
            for table, keys in config.items() for key, value in keys.items()}
    for key in ("run.seed", "output.directory"):
        flat.pop(key, None)
    return flat


def version(binary):
    """`cylpack --version`: ("cylpack 0.1.0, source revision ...", the revision)."""
    text = subprocess.run([str(binary), "--version"], capture_output=True, text=True,
                          check=True).stdout.strip()
    return text, text.rsplit(" ", 1)[-1]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--binary", default=str(ROOT / "build" / "cylpack"))
    parser.add_argument("--out", default=str(REFERENCE), help="reference JSON to write")
    parser.add_argument("--keep", help="keep the run directories under this folder")
    parser.add_argument("--seeds", default="%d-%d" % (SEEDS[0], SEEDS[-1]), metavar="FIRST-LAST",
                        help="other seeds than the reference's, to look at the scatter further "
                             "(into another --out: the test checks the reference's are SEEDS)")
    parser.add_argument("--allow-dirty", action="store_true",
                        help="accept a binary built from uncommitted changes (for trying out; "
                             "never for a committed reference)")
    args = parser.parse_args(argv)

    first, last = (int(part) for part in args.seeds.split("-"))
    seeds = list(range(first, last + 1))
    if seeds != SEEDS and pathlib.Path(args.out).resolve() == REFERENCE.resolve():
        sys.exit("regression_reference: the reference is made from seeds %d-%d; write seeds %s "
                 "elsewhere with --out" % (SEEDS[0], SEEDS[-1], args.seeds))

    version_text, revision = version(args.binary)
    if revision.endswith("-dirty") and not args.allow_dirty:
        sys.exit("regression_reference: %s is built from uncommitted changes (%s); commit and "
                 "rebuild, so that the reference names the source it came from" %
                 (args.binary, revision))

    values = {name: [] for name in QUANTITIES}
    runs, resolved = [], None
    with tempfile.TemporaryDirectory() as scratch:
        parent = pathlib.Path(args.keep or scratch)
        for seed in seeds:
            out_dir = parent / ("seed%d" % seed)
            seed_values, run = pour(args.binary, seed, out_dir)
            if run["settle_reason"] != "settled":
                raise RuntimeError("seed %d ended by %s, not settled" %
                                   (seed, run["settle_reason"]))
            for name in QUANTITIES:
                values[name].append(seed_values[name])
            runs.append(run)
            if resolved is None:
                resolved = settings(out_dir / "config.toml")
            print("seed %d: %s, %.1f s CPU, density %.4f, <CN> %.3f" %
                  (seed, run["settle_reason"], run["cpu_s"], seed_values["packing.packing_density"],
                   seed_values["coordination.mean"]), flush=True)

    quantities = {}
    slab_contacts = statistics.fmean(run["slab_contacts"] for run in runs)
    for name in QUANTITIES:
        mean, std = statistics.fmean(values[name]), statistics.stdev(values[name])
        q = {"values": values[name], "mean": mean, "std": std}
        if is_fraction(name):
            q["binomial_std"] = binomial_std(mean, slab_contacts)
        q["checked_as"] = ("rare: below %g" % RARE_LIMIT if is_rare(name, mean) else
                           "within %g x %.4g of the mean" % (TOLERANCE_STDS, tolerance_scale(q)))
        quantities[name] = q
    reference = {
        "what": "packing density, <CN> and contact-scenario fractions of the slab of a "
                "300-particle pour, one value per seed (analysis.json keys)",
        "note": NOTE,
        "command": "python3 tools/regression_reference.py " + " ".join(
            a for a in (argv if argv is not None else sys.argv[1:])),
        "pour_command": " ".join(pour_command("build/cylpack", "SEED", "DIR")),
        "date_utc": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "cylpack_version": version_text,
        "source_revision": revision,
        "seeds": seeds,
        "overrides": OVERRIDES,
        "std": "sample standard deviation (n - 1) over the seeds; binomial_std: sqrt(p (1 - p) / "
               "N) with p the mean and N the seeds' mean number of slab contacts; the tolerance "
               "is tolerance_stds x the larger of the two",
        "min_fraction": MIN_FRACTION,
        "rare_limit": RARE_LIMIT,
        "tolerance_stds": TOLERANCE_STDS,
        "settings": resolved,
        "runs": runs,
        "quantities": quantities,
    }
    out = pathlib.Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(reference, indent=1) + "\n")
    print("wrote %s (%.0f s CPU in all)" % (out, sum(r["cpu_s"] for r in runs)))
    for name, q in quantities.items():
        print("  %-30s mean %.5g  std %.3g  binomial %.3g  %s" %
              (name, q["mean"], q["std"], q.get("binomial_std", math.nan), q["checked_as"]))


if __name__ == "__main__":
    main()
