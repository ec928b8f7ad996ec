"""tools/sweep_difference.py on hand-made sweep directories, against the statistics by hand."""
import json
import math
import pathlib
import subprocess
import sys
import tempfile
import unittest

SCRIPT = pathlib.Path(__file__).resolve().parents[2] / "tools" / "sweep_difference.py"


def write_case(directory, density, steps=1000, chi=0.5):
    directory.mkdir(parents=True)
    analysis = {"packing": {"packing_density": density},
                "coordination": {"mean": 6.0, "mean_within_gap": {"dp_over_100": 7.0}},
                "orientation": {"slab": {"chi": chi}},
                "scenarios": {"face-edge": 0.2, "band-edge": 0.4},
                "forces": {"fraction_above_2_mean": 0.13, "fraction_below_0.2_mean": 0.17}}
    summary = {"steps": steps, "simulated_time": 2.5,
               "max_overlap_relative_to_equivalent_diameter": 0.03}
    (directory / "analysis.json").write_text(json.dumps(analysis))
    (directory / "summary.json").write_text(json.dumps(summary))


def run(*args):
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], capture_output=True,
                          text=True)


def row(output, aspect_ratio, label):
    for line in output.splitlines():
        fields = line.split()
        if fields and fields[0] == aspect_ratio and line[7:23].strip() == label:
            return [float(v) for v in line[23:].split()]
    raise AssertionError(f"no row {aspect_ratio} {label} in\n{output}")


class SweepDifference(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory()
        self.a = pathlib.Path(self._tmp.name, "a")
        self.b = pathlib.Path(self._tmp.name, "b")

    def tearDown(self):
        self._tmp.cleanup()

    def compare(self):
        return run(self.a, "--against", self.b)

    def test_difference_and_z_from_the_pooled_scatter(self):
        write_case(self.a / "ar1.0", 0.60, steps=1000)
        write_case(self.a / "ar1.0_r1", 0.62, steps=1200)
        write_case(self.b / "ar1.0", 0.64, steps=500)
        write_case(self.b / "ar2.0", 0.55)  # in B only: not compared
        result = self.compare()
        self.assertEqual(result.returncode, 0, result.stderr)
        n_a, mean_a, n_b, mean_b, diff, z = row(result.stdout, "1", "density")
        self.assertEqual((n_a, n_b), (2, 1))
        self.assertAlmostEqual(mean_a, 0.61, places=4)
        self.assertAlmostEqual(mean_b, 0.64, places=4)
        self.assertAlmostEqual(diff, 0.03, places=4)
        # By hand: s = 0.01 sqrt(2) (A only has two), se = s sqrt(1/2 + 1) = 0.01 sqrt(3),
        # z = 0.03 / (0.01 sqrt(3)) = sqrt(3).
        self.assertAlmostEqual(z, math.sqrt(3.0), places=2)
        self.assertEqual(row(result.stdout, "1", "steps")[:5], [2, 1100, 1, 500, -600])
        self.assertNotIn("\n     2 ", result.stdout)

    def test_no_scatter_estimate_gives_nan(self):
        write_case(self.a / "ar0.5", 0.60)
        write_case(self.b / "ar0.5", 0.61)
        result = self.compare()
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertTrue(math.isnan(row(result.stdout, "0.5", "density")[-1]))

    def test_missing_key_names_the_file(self):
        write_case(self.a / "ar1.0", 0.60)
        write_case(self.b / "ar1.0", 0.61)
        (self.b / "ar1.0" / "analysis.json").write_text(json.dumps({"packing": {}}))
        result = self.compare()
        self.assertNotEqual(result.returncode, 0)
        self.assertIn(str(self.b / "ar1.0" / "analysis.json"), result.stderr)
        self.assertIn("packing.packing_density", result.stderr)

    def test_no_common_aspect_ratio_is_an_error(self):
        write_case(self.a / "ar1.0", 0.60)
        write_case(self.b / "ar2.0", 0.61)
        result = self.compare()
        self.assertNotEqual(result.returncode, 0)
        self.assertIn("no L/D", result.stderr)


if __name__ == "__main__":
    unittest.main()
