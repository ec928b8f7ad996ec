"""The regression packing: one fresh pour against tests/regression/packing300.json.

The reference holds, for ten seeds of a 300-particle pour (tools/regression_reference.py), the
slab's packing density, <CN> and contact-scenario fractions, and their mean and standard
deviation. This test pours a seed that is not among the ten, with the same overrides and the same
code that reads analysis.json, so that its packing is a fresh sample of the same physics, not a
copy of the reference's own output, and checks each quantity against the reference mean within
TOLERANCE_STDS = 4 times its scale: the std of the ten seeds, for a scenario fraction at least its
counting noise sqrt(p (1 - p) / N) over the ~500 slab contacts (regression_reference.py says why).

Why 4: the fresh value x and the mean m and sample std s of n = 10 seeds are independent draws,
so for normal scatter (x - m) / (s sqrt(1 + 1/n)) follows Student's t with 9 degrees of freedom,
and |x - m| > 4 s means |t| > 3.81: probability 0.41 % for one quantity (not the 0.006 % of a
normal with a known std: ten seeds leave s itself uncertain by about a quarter). For 12 quantities
at once a correct engine would fail with probability at most 12 x 0.41 % = 5 %; this test checks
8 this way (density, <CN> and the six fractions above 1 %), at most 3.3 %, and less, since the
fractions are correlated (they sum to 1) and their floor makes their tolerance wider. Measured:
of seeds 11-40, none lies beyond the tolerance in any quantity (the worst, this seed's edge-edge,
at 3.8). A pour is deterministic, so that is the chance per change that alters the trajectory
(any change of rounding does) without changing the physics, not per run.

The fractions below 1 % (face-face, band-band-parallel: 1 to 3 of the ~500 contacts) are checked
only to stay below 3 %: for a Poisson count of mean 5 (a fraction just below 1 %), 16 or more has
probability 1e-4; seeds 1-40 reach at most 1.6 %.

Reference made by tools/regression_reference.py at source revision 2c39f68a8647 (commit 2c39f68,
whose engine is that of main 8c6a53a), on 2026-12-24 UTC.
"""
import json
import os
import pathlib
import statistics
import sys
import tempfile
import unittest

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
import regression_reference as reference_tool  # noqa: E402

BINARY = os.environ.get("CYLPACK_BINARY") or (
    str(ROOT / "build" / "cylpack") if (ROOT / "build" / "cylpack").exists() else None)
REFERENCE = ROOT / "tests" / "regression" / "packing300.json"
TEST_SEED = 11
TOLERANCE_STDS = 4.0
REMAKE = ("if the physics changed on purpose, remake the reference with `python3 "
          "tools/regression_reference.py --binary build/cylpack` from a committed tree and commit "
          "it naming the issue that changed it; otherwise this is a regression")


def load_reference():
    return json.loads(REFERENCE.read_text())


class ReferenceFile(unittest.TestCase):
    """The reference is the one this test and the script describe."""

    def test_seeds_and_overrides(self):
        reference = load_reference()
        self.assertEqual(reference["overrides"], reference_tool.OVERRIDES,
                         "the reference was made with other overrides than "
                         "tools/regression_reference.py pours now; " + REMAKE)
        self.assertEqual(reference["seeds"], reference_tool.SEEDS)
        self.assertEqual(len(reference["seeds"]), 10)
        self.assertNotIn(TEST_SEED, reference["seeds"],
                         "the test's seed must be a fresh sample, not one of the reference's")
        self.assertEqual(sorted(reference["quantities"]), sorted(reference_tool.QUANTITIES))
        self.assertEqual(reference["tolerance_stds"], TOLERANCE_STDS)
        self.assertEqual(reference["min_fraction"], reference_tool.MIN_FRACTION)
        self.assertEqual(reference["rare_limit"], reference_tool.RARE_LIMIT)
        self.assertFalse(reference["source_revision"].endswith("-dirty"))

    def test_mean_and_std_are_those_of_the_values(self):
        reference = load_reference()
        for name, q in reference["quantities"].items():
            with self.subTest(quantity=name):
                self.assertEqual(len(q["values"]), 10)
                self.assertAlmostEqual(q["mean"], statistics.fmean(q["values"]), delta=1e-12)
                self.assertAlmostEqual(q["std"], statistics.stdev(q["values"]), delta=1e-12)
                if "binomial_std" in q:
                    contacts = statistics.fmean(r["slab_contacts"] for r in reference["runs"])
                    self.assertAlmostEqual(q["binomial_std"],
                                           reference_tool.binomial_std(q["mean"], contacts),
                                           delta=1e-12)
                self.assertEqual("binomial_std" in q, reference_tool.is_fraction(name))
                if not reference_tool.is_rare(name, q["mean"]):
                    self.assertGreater(q["std"], 0.0, "a checked quantity needs a scatter")


@unittest.skipUnless(BINARY, "CYLPACK_BINARY not set and no build/cylpack (ctest sets it)")
class RegressionPacking(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.reference = load_reference()
        cls._tmp = tempfile.TemporaryDirectory()
        cls.run_dir = pathlib.Path(cls._tmp.name) / ("seed%d" % TEST_SEED)
        cls.values, cls.pour_run = reference_tool.pour(BINARY, TEST_SEED, cls.run_dir)

    @classmethod
    def tearDownClass(cls):
        cls._tmp.cleanup()

    def test_settled(self):
        self.assertEqual(self.pour_run["settle_reason"], "settled",
                         "seed %d did not settle by run.max_time (%d steps); the reference's seeds "
                         "settled in %s steps; %s" %
                         (TEST_SEED, self.pour_run["steps"],
                          "-".join(str(f(r["steps"] for r in self.reference["runs"]))
                                   for f in (min, max)), REMAKE))

    @unittest.skipIf(reference_tool.tomllib is None,
                     "no tomllib (Python < 3.11) to read config.toml")
    def test_settings_are_the_references(self):
        # A changed default changes the pour as much as a changed override: every key the
        # reference's config.toml and this one share must have its value (new keys may come).
        now = reference_tool.settings(self.run_dir / "config.toml")
        then = self.reference["settings"]
        if then is None:
            self.skipTest("the reference was made without tomllib: no settings recorded")
        changed = ["%s = %r (reference %r)" % (key, now[key], then[key])
                   for key in sorted(set(now) & set(then)) if now[key] != then[key]]
        self.assertFalse(changed, "the pour's settings differ from the reference's: %s; %s" %
                         ("; ".join(changed), REMAKE))

    def test_quantities_within_tolerance(self):
        failures = []
        for name, q in self.reference["quantities"].items():
            value, mean, std = self.values[name], q["mean"], q["std"]
            if reference_tool.is_rare(name, mean):
                if value >= reference_tool.RARE_LIMIT:
                    failures.append(
                        "%s = %.6g, a fraction whose reference mean %.6g (std %.3g) is below %g, "
                        "is now %g or more" % (name, value, mean, std, reference_tool.MIN_FRACTION,
                                               reference_tool.RARE_LIMIT))
                continue
            scale = reference_tool.tolerance_scale(q)
            if abs(value - mean) > TOLERANCE_STDS * scale:
                failures.append(
                    "%s = %.6g is %+.1f x %.3g from the reference mean %.6g (std %.3g over seeds "
                    "%d-%d%s; tolerance %g x %.3g = %.3g)" %
                    (name, value, (value - mean) / scale, scale, mean, std,
                     min(self.reference["seeds"]), max(self.reference["seeds"]),
                     ", binomial std %.3g" % q["binomial_std"] if "binomial_std" in q else "",
                     TOLERANCE_STDS, scale, TOLERANCE_STDS * scale))
        self.assertFalse(failures, "seed %d against %s (source revision %s):\n  %s\n%s" %
                         (TEST_SEED, REFERENCE.relative_to(ROOT),
                          self.reference["source_revision"], "\n  ".join(failures), REMAKE))

if __name__ == "__main__":
    unittest.main()
