"""bench/liggghts/compare.py --progress on hand-written logs: LIGGGHTS thermo blocks chained (each
run's CPU column restarts at 0), cylpack's progress lines with and without their wall field, and
the wall seconds at a simulated time interpolated by hand."""
import importlib.util
import math
import os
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
        # liggghts_input's own default is 0.2 d_p = 2 mm, what every run before e53de26 used.
        for skin, expected in ((None, "neighbor 0.002 bin"), (0.001, "neighbor 0.001 bin")):
            extra = {} if skin is None else {"skin": skin}
            text, _, _ = compare.liggghts_input("spheres", 10, 0.05, 0.3, 0.01, None, 0.005,
                                                2500.0, 10007, **extra)
            self.assertIn(expected, text.splitlines())

    def test_the_default_skin_follows_the_sphere_size(self):
        # 0.4 sphere diameters, at most 2 mm: the 52-sphere clump's r = 1.25 mm spheres get 1 mm
        # (tuned in 2c2fb1e); the 8-sphere clump (r = 2.5 mm) and the spheres keep 2 mm.
        radii = {"ms4": compare.glued_cylinder(4)[0][3], "ms2": compare.glued_cylinder(2)[0][3],
                 "spheres": 0.5 * compare.DP * 1.5 ** (1.0 / 3.0)}
        self.assertAlmostEqual(radii["ms4"], 0.00125, places=12)
        self.assertAlmostEqual(compare.default_skin(radii["ms4"]), 0.001, places=12)
        self.assertAlmostEqual(compare.default_skin(radii["ms2"]), 0.002, places=12)
        self.assertAlmostEqual(compare.default_skin(radii["spheres"]), 0.002, places=12)

    def test_a_skin_that_is_not_positive_is_refused(self):
        run = subprocess.run([sys.executable, str(SCRIPT), "--skin", "0", "--progress"],
                             capture_output=True, text=True)
        self.assertEqual(run.returncode, 2)
        self.assertIn("--skin must be a positive length", run.stderr)


class Split(unittest.TestCase):
    """LIGGGHTS' own decomposition of the 0.2 x 0.2 x 2 m box on 2 processes is 1 by 1 by 2 (its
    log says so): the lower process holds the whole bed once the particles have fallen. "xy"
    asks for columns instead; the processors command must come before the box is made."""

    def script(self, **extra):
        return compare.liggghts_input("spheres", 10, 0.05, 0.3, 0.01, None, 0.005, 2500.0, 10007,
                                      **extra)[0].splitlines()

    def test_xy_cuts_columns_before_the_box_is_made(self):
        lines = self.script(split="xy")
        self.assertEqual(lines.count("processors * * 1"), 1)
        self.assertLess(lines.index("processors * * 1"), lines.index("create_box 1 domain"))
        resumed = compare.resume_script("\n".join(lines), "restart_a.bin").splitlines()
        self.assertLess(resumed.index("processors * * 1"),
                        resumed.index("read_restart restart_a.bin"))

    def test_auto_leaves_it_to_liggghts(self):
        # liggghts_input's own default, what every run before 453f815 used.
        for lines in (self.script(), self.script(split="auto")):
            self.assertFalse(any(l.startswith("processors") for l in lines))

    def test_an_unknown_split_is_refused(self):
        with self.assertRaises(ValueError):
            self.script(split="z")
        run = subprocess.run([sys.executable, str(SCRIPT), "--split", "z", "--progress"],
                             capture_output=True, text=True)
        self.assertEqual(run.returncode, 2)
        self.assertIn("--split", run.stderr)


class Resume(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        with tempfile.TemporaryDirectory() as tmp:
            template = pathlib.Path(tmp) / "cylinder_4.txt"
            template.write_text("".join("%g %g %g %g\n" % s for s in compare.glued_cylinder(4)))
            cls.SCRIPT = compare.liggghts_input("multisphere", 10, 0.05, 0.3, 0.01, str(template),
                                                0.00125, 4929.0, 10007, restart_every=0.002)[0]

    # A first run's log: steps 0..400, wall 10 s per 100 steps, killed after step 400.
    FIRST_RUN_LOG = "Step Atoms ke CPU\n" + "".join(f"{100 * k} 10 0.1 {10.0 * k}\n"
                                                     for k in range(5))

    def test_the_first_run_writes_restart_files_in_turn(self):
        lines = self.SCRIPT.splitlines()
        # dt = 0.2 Rayleigh time of a 1.25 mm sphere = 2.163e-5 s; 0.002 s is 92 steps.
        self.assertIn("restart 92 restart_a.bin restart_b.bin", lines)
        self.assertLess(lines.index("run 1"), lines.index("restart 92 restart_a.bin restart_b.bin"))
        without = compare.liggghts_input("spheres", 10, 0.05, 0.3, 0.01, None, 0.005, 2500.0,
                                         10007)[0]
        self.assertFalse(any(l.startswith("restart ") for l in without.splitlines()))

    def test_the_resumed_script_reads_the_restart_and_inserts_nothing(self):
        resumed = compare.resume_script(self.SCRIPT, "restart_b.bin").splitlines()
        first = self.SCRIPT.splitlines()
        # In the place of the box (region domain + create_box), before any setting.
        box = next(i for i, l in enumerate(first) if l.startswith("region domain"))
        self.assertEqual(resumed[box], "read_restart restart_b.bin")
        for gone in ("region domain", "region fill", "fix pts", "fix pdd", "fix ins",
                     "create_box"):
            self.assertFalse(any(l.startswith(gone) for l in resumed), gone)
        self.assertNotIn("run 1", resumed)
        # Everything else as it was, in order: settings, the multisphere fix, output, the run.
        kept = [l for l in first if not l.startswith(("region ", "create_box", "fix pts",
                                                      "fix pdd", "fix ins")) and l != "run 1"]
        self.assertEqual([l for l in resumed if not l.startswith("read_restart")], kept)
        self.assertIn("fix ms all multisphere", resumed)
        self.assertEqual(resumed[-1], "run %d upto" % round(0.01 / 2.16349581e-05))

    def test_newest_restart_first(self):
        with tempfile.TemporaryDirectory() as tmp:
            d = pathlib.Path(tmp)
            self.assertEqual(compare.latest_restart(tmp), [])
            for name, mtime in (("restart_a.bin", 2000), ("restart_b.bin", 1000)):
                (d / name).write_bytes(b"x")
                os.utime(d / name, (mtime, mtime))
            self.assertEqual([pathlib.Path(p).name for p in compare.latest_restart(tmp)],
                             ["restart_a.bin", "restart_b.bin"])

    def test_a_restart_forced_by_sigterm_is_taken_by_its_age(self):
        # LIGGGHTS writes restart_forced_liggghts_<step>.data when stopped with SIGTERM (seen
        # on 2026-12-22: "WARNING: Forced restart written"); a later run's files may be newer.
        with tempfile.TemporaryDirectory() as tmp:
            d = pathlib.Path(tmp)
            for name, mtime in (("restart_a.bin", 2000), ("restart_b.bin", 1000),
                                ("restart_forced_liggghts_27834.data", 3000),
                                ("restart_forced_liggghts_100.data", 500),
                                ("restart_forced_liggghts_100.txt", 4000)):
                (d / name).write_bytes(b"x")
                os.utime(d / name, (mtime, mtime))
            self.assertEqual([pathlib.Path(p).name for p in compare.latest_restart(tmp)],
                             ["restart_forced_liggghts_27834.data", "restart_a.bin",
                              "restart_b.bin", "restart_forced_liggghts_100.data"])

    def test_a_resumed_log_continues_from_the_restart_step(self):
        # First run: steps 0..400, wall 10 s per 100 steps; killed after step 400. Its restart
        # file was written at step 200 (wall 20 s); the resumed run goes from 200 to 600 at 5 s
        # per 100 steps. Steps 200..400 of the first run were redone: not counted.
        first = self.FIRST_RUN_LOG
        resumed = "Step Atoms ke CPU\n" + "".join(f"{200 + 100 * k} 10 0.1 {5.0 * k}\n"
                                                   for k in range(5))
        with tempfile.TemporaryDirectory() as tmp:
            d = pathlib.Path(tmp)
            (d / "log.liggghts").write_text(first)
            (d / "log.resume1.liggghts").write_text(resumed)
            logs = compare.liggghts_logs(tmp)
            self.assertEqual([pathlib.Path(p).name for p in logs],
                             ["log.liggghts", "log.resume1.liggghts"])
            points = compare.chained_progress(logs, 0.001)
        self.assertEqual(points, [(0.0, 0.0), (0.1, 10.0), (0.2, 20.0), (0.3, 25.0),
                                  (0.4, 30.0), (0.5, 35.0), (0.6, 40.0)])

    def test_a_restart_after_the_last_logged_line(self):
        # Killed after the restart at step 450 but before the thermo line at 500: the wall at
        # 450 is the last interval's rate (10 s per 100 steps) carried on, 45 s.
        first = self.FIRST_RUN_LOG
        resumed = "Step Atoms ke CPU\n450 10 0.1 0\n550 10 0.1 5\n"
        with tempfile.TemporaryDirectory() as tmp:
            d = pathlib.Path(tmp)
            (d / "log.liggghts").write_text(first)
            (d / "log.resume1.liggghts").write_text(resumed)
            points = compare.chained_progress(compare.liggghts_logs(tmp), 0.001)
        self.assertEqual(points[-2:], [(0.45, 45.0), (0.55, 50.0)])
        self.assertEqual(points[:-2], [(0.0, 0.0), (0.1, 10.0), (0.2, 20.0), (0.3, 30.0), (0.4, 40.0)])


if __name__ == "__main__":
    unittest.main()
