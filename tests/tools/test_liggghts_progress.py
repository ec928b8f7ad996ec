"""bench/liggghts/compare.py --progress on hand-written logs: LIGGGHTS thermo blocks chained (each
run's CPU column restarts at 0), cylpack's progress lines with and without their wall field, and
the wall seconds at a simulated time interpolated by hand."""
import importlib.util
import math
import pathlib
import subprocess
import sys
import tempfile
import unittest

SCRIPT = pathlib.Path(__file__).resolve().parents[2] / "bench" / "liggghts" / "compare.py"
spec = importlib.util.spec_from_file_location("compare", SCRIPT)
compare = importlib.util.module_from_spec(spec)
spec.loader.exec_module(compare)

# Two runs as compare.py writes them: `run 1` (the insertion), then `run N upto`.
LIGGGHTS_LOG = """\
thermo_style custom step atoms c_ke cpu
    Step    Atoms             ke            CPU
       0        0              0              0
       1      100           0.02            1.5
Loop time of 1.5 on 2 procs for 1 steps with 100 atoms
Pair  time (%) = 0.1 (1)
    Step    Atoms             ke            CPU
       1      100           0.02              0
     101      100           0.03             20
     201      100           0.01             60
"""


def cylpack_line(t, step, rate, wall=None):
    wall_field = "" if wall is None else f"wall {wall:.1f} s  "
    return (f"t = {t:.4f} s  step {step}  {wall_field}{rate:.0f} steps/s  KE/(N m g d_p) = 1e+00  "
            "contacts 10 + 2 wall  max overlap 1e-04 m  ETA (to max_time) 9 s\n")


class Progress(unittest.TestCase):
    def test_liggghts_runs_are_chained(self):
        with tempfile.TemporaryDirectory() as tmp:
            log = pathlib.Path(tmp) / "log.liggghts"
            log.write_text(LIGGGHTS_LOG)
            points = compare.liggghts_progress(str(log), dt=0.5)
        # The second run's CPU column starts again at 0: offset by the first run's 1.5 s.
        self.assertEqual(points, [(0.0, 0.0), (0.5, 1.5), (0.5, 1.5), (50.5, 21.5),
                                  (100.5, 61.5)])

    def test_cylpack_lines_old_and_new(self):
        with tempfile.TemporaryDirectory() as tmp:
            log = pathlib.Path(tmp) / "log.txt"
            log.write_text("cylpack pour: 10 cylinders\n" + cylpack_line(0.1, 200, 100) +
                           cylpack_line(0.2, 400, 50, wall=8.0))
            points = compare.cylpack_progress(str(log))
        # Without the field the wall is steps / (steps/s): 200 / 100.
        self.assertEqual(points, [(0.1, 2.0), (0.2, 8.0)])

    def test_wall_at_interpolates_and_stops_at_the_end(self):
        points = [(0.5, 10.0), (1.0, 30.0)]
        self.assertAlmostEqual(compare.wall_at(points, 0.25), 5.0)   # from (0, 0)
        self.assertAlmostEqual(compare.wall_at(points, 0.75), 20.0)
        self.assertAlmostEqual(compare.wall_at(points, 1.0), 30.0)
        self.assertTrue(math.isnan(compare.wall_at(points, 1.01)))

    def test_ratio_to_cylpack_at_the_same_simulated_time(self):
        # cylpack: wall = 100 t; ms4: wall = 300 t (dt 0.001, thermo every 100 steps): 3.00 x.
        with tempfile.TemporaryDirectory() as tmp:
            out = pathlib.Path(tmp)
            (out / "cylpack").mkdir()
            (out / "cylpack" / "log.txt").write_text(
                "".join(cylpack_line(0.1 * k, 100 * k, 10, wall=10.0 * k) for k in range(1, 11)))
            (out / "ms4").mkdir()
            (out / "ms4" / "in.pour").write_text("units si\ntimestep 0.001\n")
            rows = "".join(f"{100 * k} 100 0.1 {30.0 * k}\n" for k in range(0, 11))
            (out / "ms4" / "log.liggghts").write_text("Step Atoms ke CPU\n" + rows)
            text = subprocess.run([sys.executable, str(SCRIPT), "--progress", "--out", str(out)],
                                  capture_output=True, text=True, check=True).stdout
        ratios = [line.split()[-1] for line in text.splitlines()
                  if line.strip()[:1].isdigit()]
        self.assertEqual(len(ratios), 30)
        self.assertEqual(set(ratios), {"(3.00)"})
        self.assertIn("ms4: last logged t = 1.0000 s at 300.0 s wall", text)


class Skin(unittest.TestCase):
    def test_the_skin_reaches_the_script(self):
        # The default is 0.2 d_p = 2 mm, what every run before session 15 used.
        for skin, expected in ((None, "neighbor 0.002 bin"), (0.001, "neighbor 0.001 bin")):
            extra = {} if skin is None else {"skin": skin}
            text, _, _ = compare.liggghts_input("spheres", 10, 0.05, 0.3, 0.01, None, 0.005,
                                                2500.0, 10007, **extra)
            self.assertIn(expected, text.splitlines())

    def test_a_skin_that_is_not_positive_is_refused(self):
        run = subprocess.run([sys.executable, str(SCRIPT), "--skin", "0", "--progress"],
                             capture_output=True, text=True)
        self.assertEqual(run.returncode, 2)
        self.assertIn("--skin must be a positive length", run.stderr)


if __name__ == "__main__":
    unittest.main()
