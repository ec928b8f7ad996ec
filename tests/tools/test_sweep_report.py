"""tools/sweep_report.py's error bars on a hand-made sweep directory, against the statistics by
hand: the standard error sigma / sqrt(n) from the pooled standard deviation of one packing, and
each L/D's own standard deviation where too few packings are paired."""
import csv
import json
import math
import os
import pathlib
import sys
import tempfile
import unittest

from debian_python import matplotlib_or_reexec

matplotlib = matplotlib_or_reexec(__file__)  # sweep_report draws with it
if matplotlib is None:
    raise ImportError("matplotlib is needed: apt-get install python3-matplotlib")

TOOLS = pathlib.Path(__file__).resolve().parents[2] / "tools"
sys.path.insert(0, str(TOOLS))
import sweep_report  # noqa: E402

KEY = "packing.packing_density"


def write_sweep(directory, values):
    """A sweep directory with sweep.json, sweep.csv and sweep_cases.csv for {L/D: [density, ...]}
    (sweep.csv's mean, std and n computed here, as the sweep writes them)."""
    directory.mkdir(parents=True)
    cases, rows, case_rows = [], [], []
    for ratio, densities in values.items():
        n = len(densities)
        mean = sum(densities) / n
        std = math.sqrt(sum((d - mean) ** 2 for d in densities) / (n - 1)) if n > 1 else ""
        rows.append({"aspect_ratio": ratio, "cases": n, "settled": n, KEY + ".mean": mean,
                     KEY + ".std": std, KEY + ".n": n})
        for k, density in enumerate(densities):
            name = f"ar{ratio}" + (f"_r{k}" if k else "")
            cases.append({"name": name, "aspect_ratio": ratio, "state": "done"})
            case_rows.append({"name": name, "aspect_ratio": ratio, KEY: density})
    (directory / "sweep.json").write_text(json.dumps({"replicas": 1, "cases": cases}))
    for file_name, table in (("sweep.csv", rows), ("sweep_cases.csv", case_rows)):
        with open(directory / file_name, "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=list(table[0]))
            writer.writeheader()
            writer.writerows(table)


class ErrorBars(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = pathlib.Path(self.tmp.name)

    def tearDown(self):
        self.tmp.cleanup()

    def test_pooled_standard_error_where_enough_packings_are_paired(self):
        # Squared deviations: 0.5 -> 2 x 0.01^2 (1 dof), 1.0 -> 2 x 0.01^2 (2 dof); 2.0 alone.
        # sigma = sqrt(4e-4 / 3).
        write_sweep(self.root / "s", {0.5: [0.60, 0.62], 1.0: [0.64, 0.65, 0.66], 2.0: [0.58]})
        sweep = sweep_report.Sweep(str(self.root / "s"))
        bars, note = sweep.bars(KEY)
        sigma = math.sqrt(4e-4 / 3)
        for bar, n in zip(bars, (2, 3, 1)):
            self.assertAlmostEqual(bar, sigma / math.sqrt(n), places=12)
        self.assertIn("σ = 0.012", note)
        self.assertIn("3 dof", note)
        self.assertIn("1-3 packings", sweep_report.ld_legend_note(sweep))

    def test_own_spread_where_too_few_are_paired(self):
        # One pair: 1 dof < MIN_POOLED_DOF, so each L/D's own std (none for one packing).
        write_sweep(self.root / "s", {0.5: [0.60, 0.62], 2.0: [0.58]})
        sweep = sweep_report.Sweep(str(self.root / "s"))
        bars, note = sweep.bars(KEY)
        self.assertAlmostEqual(bars[0], math.sqrt(2e-4), places=12)
        self.assertEqual(bars[1], 0.0)
        self.assertIn("std", note)

    def test_own_spread_when_not_pooled(self):
        write_sweep(self.root / "s", {0.5: [0.60, 0.62], 1.0: [0.64, 0.65, 0.66], 2.0: [0.58]})
        sweep = sweep_report.Sweep(str(self.root / "s"))
        bars, _ = sweep.bars(KEY, pooled=False)
        self.assertAlmostEqual(bars[0], math.sqrt(2e-4), places=12)
        self.assertAlmostEqual(bars[1], 0.01, places=12)
        self.assertEqual(bars[2], 0.0)

    def test_figure_4a_is_drawn_with_the_bars(self):
        write_sweep(self.root / "s", {0.9: [0.64, 0.65], 1.0: [0.64, 0.65, 0.66], 1.1: [0.63]})
        sweep = sweep_report.Sweep(str(self.root / "s"))
        out = self.root / "out"
        out.mkdir()
        self.assertEqual(sweep_report.fig04a(sweep, str(out)), "fig04a_packing_density.png")
        self.assertGreater((out / "fig04a_packing_density.png").stat().st_size, 1000)


if __name__ == "__main__":
    unittest.main()
