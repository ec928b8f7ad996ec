"""tools/report.py's plots of the porosity against the distance to the wall: made from
radial_porosity.csv (a tube) or wall_porosity.csv (a closed box) when the run has the file, with
the axes labelled r / d_pe (or the distance / d_pe) and porosity, and skipped when it has not.
Checked on hand-made run directories through report.plot_wall_profiles, reading the SVG's text
(report.py keeps SVG text as text).
"""
import os
import pathlib
import sys
import tempfile
import unittest

from debian_python import matplotlib_or_reexec

matplotlib = matplotlib_or_reexec(__file__)

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
import report  # noqa: E402

ANALYSIS = {"container": {"shape": "tube", "bulk_porosity": 0.42,
                          "bulk_z_range_m": [0.02, 0.08], "tube_to_particle_ratio": 5.0}}


@unittest.skipIf(matplotlib is None, "no matplotlib")
class WallProfilePlots(unittest.TestCase):
    def setUp(self):
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        self.plt = plt
        self.scratch = tempfile.TemporaryDirectory(prefix="cylpack_wall_profiles_")
        self.addCleanup(self.scratch.cleanup)
        self.run_dir = os.path.join(self.scratch.name, "run")
        self.out = os.path.join(self.run_dir, "report")
        os.makedirs(self.out)

    def write(self, name, header, rows):
        with open(os.path.join(self.run_dir, name), "w") as f:
            f.write(header + "\n")
            for r in rows:
                f.write(",".join("%g" % v for v in r) + "\n")

    def plot(self, analysis=ANALYSIS):
        p = report.Plotter(self.out, self.plt)
        return report.plot_wall_profiles(p, self.run_dir, analysis), p.plots

    def svg_text(self, name):
        with open(os.path.join(self.out, name + ".svg")) as f:
            return f.read()

    def test_radial_profile_is_plotted_with_its_axes(self):
        rows = [(0.0005 * k, 0.0005 * k / 0.0114, 0.3 + 0.01 * k) for k in range(40)]
        self.write("radial_porosity.csv", "r_m,r_over_dpe,porosity", rows)
        made, plots = self.plot()
        self.assertEqual(made, ["radial_porosity"])
        self.assertEqual([q["name"] for q in plots], ["radial_porosity"])
        for ext in report.FORMATS:
            self.assertTrue(os.path.exists(os.path.join(self.out, "radial_porosity." + ext)))
        text = self.svg_text("radial_porosity")
        self.assertIn("r / d_pe", text)
        self.assertIn("porosity", text)
        self.assertIn("bulk porosity 0.4200", text)

    def test_wall_profile_of_a_closed_box(self):
        rows = [(0.0005 * k, 0.0005 * k / 0.0114, 0.9 - 0.01 * k) for k in range(40)]
        self.write("wall_porosity.csv", "distance_m,distance_over_dpe,porosity", rows)
        made, _ = self.plot({"container": {"shape": "box", "bulk_porosity": 0.4,
                                           "bulk_z_range_m": [0.02, 0.08]}})
        self.assertEqual(made, ["wall_porosity"])
        text = self.svg_text("wall_porosity")
        self.assertIn("distance to the nearest side wall / d_pe", text)
        self.assertIn("porosity", text)

    def test_wall_orientation_is_plotted_when_present(self):
        self.write("wall_orientation.csv", "distance_m,distance_over_dpe,count,"
                   "mean_abs_theta_z_deg,mean_abs_cos_wall_normal",
                   [(0.0014, 0.125, 12, 40.0, 0.2), (0.0043, 0.375, 0, 0.0, 0.0),
                    (0.0072, 0.625, 9, 30.0, 0.45)])
        made, _ = self.plot()
        self.assertEqual(made, ["wall_orientation"])
        text = self.svg_text("wall_orientation")
        self.assertIn("distance of the centre from the side wall / d_pe", text)

    def test_no_file_no_plot(self):
        made, plots = self.plot({"container": {"shape": "periodic_box"}})
        self.assertEqual(made, [])
        self.assertEqual(plots, [])
        self.assertEqual(os.listdir(self.out), [])
        # An analysis.json from before containers (no container block) makes none either.
        self.assertEqual(self.plot({})[0], [])


if __name__ == "__main__":
    unittest.main()
