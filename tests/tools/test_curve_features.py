"""tools/curve_features.py on hand-made sweep directories, against the statistics by hand."""
import json
import math
import pathlib
import subprocess
import sys
import tempfile
import unittest

TOOLS = pathlib.Path(__file__).resolve().parents[2] / "tools"
SCRIPT = TOOLS / "curve_features.py"
sys.path.insert(0, str(TOOLS))
from sweep_cases import pooled_std  # noqa: E402


def write_case(directory, density):
    directory.mkdir(parents=True)
    (directory / "analysis.json").write_text(json.dumps({"packing": {"packing_density": density}}))


def run(*args):
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], capture_output=True,
                          text=True)


def rows_after(text, header, skip=1):
    """The whitespace-split rows of the table that starts skip lines after the first line that
    starts with header."""
    lines = text.splitlines()
    start = next(k for k, line in enumerate(lines) if line.startswith(header)) + skip
    rows = []
    for line in lines[start:]:
        parts = line.split()
        if len(parts) < 3 or not parts[0][0].isdigit():
            break
        rows.append(parts)
    return rows


class PooledStd(unittest.TestCase):
    def test_by_hand(self):
        # Group means 2 and 3; squared deviations 1 + 1 and 1 + 1 + 4; 1 + 2 degrees of freedom.
        sigma, dof = pooled_std([[1.0, 3.0], [2.0, 2.0, 5.0], [7.0]])
        self.assertEqual(dof, 3)
        self.assertAlmostEqual(sigma, math.sqrt(8.0 / 3.0), places=14)

    def test_no_group_of_two(self):
        sigma, dof = pooled_std([[1.0], [2.0]])
        self.assertEqual(dof, 0)
        self.assertTrue(math.isnan(sigma))


class CurveFeatures(unittest.TestCase):
    def test_pooled_standard_errors_and_departures(self):
        with tempfile.TemporaryDirectory() as tmp:
            sweep = pathlib.Path(tmp)
            # Pairs at 1.0 and 2.0 (spreads 0.02 and 0.04), one packing at 3.0.
            for name, density in [("ar1.0", 0.60), ("ar1.0_r1", 0.62), ("ar2.0", 0.66),
                                  ("ar2.0_r1", 0.70), ("ar3.0", 0.64)]:
                write_case(sweep / name, density)
            result = run(sweep, "--pooled")
            self.assertEqual(result.returncode, 0, result.stderr)
            # Pooled: (0.01^2 * 2 + 0.02^2 * 2) / 2 dof.
            sigma = math.sqrt((2 * 0.01 ** 2 + 2 * 0.02 ** 2) / 2)
            self.assertIn(f"pooled standard deviation of one packing {sigma:.5f} (2 degrees",
                          result.stdout)
            table = rows_after(result.stdout, "   L/D")
            self.assertEqual([float(r[0]) for r in table], [1.0, 2.0, 3.0])
            self.assertAlmostEqual(float(table[0][4]), sigma / math.sqrt(2), places=5)
            self.assertAlmostEqual(float(table[2][4]), sigma, places=5)  # n = 1 gets one too
            # 2.0 against the line through 1.0 (0.61) and 3.0 (0.64): 0.68 - 0.625 = 0.055.
            departures = rows_after(result.stdout, "departure", skip=2)
            self.assertEqual(len(departures), 1)
            se = math.sqrt(sigma ** 2 / 2 + 0.25 * sigma ** 2 / 2 + 0.25 * sigma ** 2)
            self.assertAlmostEqual(float(departures[0][1]), 0.055, places=5)
            self.assertAlmostEqual(float(departures[0][2]), se, places=5)
            # Without --pooled the single packing has no standard error.
            plain = rows_after(run(sweep).stdout, "   L/D")
            self.assertEqual(plain[2][4], "nan")

    def test_pooled_needs_a_replica(self):
        with tempfile.TemporaryDirectory() as tmp:
            write_case(pathlib.Path(tmp) / "ar1.0", 0.6)
            result = run(tmp, "--pooled")
            self.assertNotEqual(result.returncode, 0)
            self.assertIn("--pooled needs", result.stderr)


if __name__ == "__main__":
    unittest.main()
