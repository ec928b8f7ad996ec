"""tools/sweep_archive.py on hand-made sweep directories.

The truth is the source directory itself: what is archived must be byte-identical to it (the
gzip copies after decompression), what is left out must be absent, and an archived case copied
back into a sweep directory must be one that `cylpack sweep` keeps as done (the binary's own
--dry-run, where CYLPACK_BINARY names it, as ctest does).
"""
import gzip
import json
import math
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import unittest

TOOLS = pathlib.Path(__file__).resolve().parents[2] / "tools"
SCRIPT = TOOLS / "sweep_archive.py"
sys.path.insert(0, str(TOOLS))
from sweep_cases import force_network_segments  # noqa: E402
BINARY = os.environ.get("CYLPACK_BINARY")

CURVES = ("rdf.csv", "theta_z_hist.csv", "stack_sizes.csv", "force_pdf_log.csv")
LARGE = ("packing.csv", "contacts.csv", "particle_measures.csv")


def write_case(directory, aspect_ratio="1.0", finished=True, config_text=None, steps=1000):
    directory.mkdir(parents=True)
    summary = {"steps": steps, "simulated_time": 1.2}
    if finished:
        summary["settle_reason"] = "settled"
    (directory / "summary.json").write_text(json.dumps(summary))
    (directory / "analysis.json").write_text(json.dumps({"packing": {"packing_density": 0.64}}))
    (directory / "config.toml").write_text(config_text or f"[particles]\naspect_ratio = {aspect_ratio}\n")
    (directory / "log.txt").write_text("step 1\n")
    for name in CURVES:
        (directory / name).write_text(f"x,y\n1,{len(name)}\n")
    for name in LARGE:
        (directory / name).write_text("id,x\n" + "".join(f"{i},{i * 0.001}\n" for i in range(2000)))
    (directory / "checkpoint.bin").write_bytes(b"\0" * 64)
    (directory / "surfaces.vtp").write_text("<VTKFile/>")
    (directory / "report").mkdir()
    (directory / "report" / "index.html").write_text("<html/>")


def run(*args):
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], capture_output=True,
                          text=True)


class SweepArchive(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory()
        self.root = pathlib.Path(self._tmp.name)
        self.sweep = self.root / "sweep"
        self.dest = self.root / "results"

    def tearDown(self):
        self._tmp.cleanup()

    def test_keeps_the_small_files_byte_for_byte_and_leaves_out_the_large(self):
        write_case(self.sweep / "ar1.0")
        result = run(self.sweep, self.dest)
        self.assertEqual(result.returncode, 0, result.stderr)
        kept = sorted(p.name for p in (self.dest / "ar1.0").iterdir())
        self.assertEqual(kept, sorted(["config.toml", "summary.json", "analysis.json", "log.txt",
                                       *CURVES]))
        for name in kept:
            self.assertEqual((self.dest / "ar1.0" / name).read_bytes(),
                             (self.sweep / "ar1.0" / name).read_bytes(), name)

    def test_unfinished_cases_and_other_directories_are_left_out(self):
        write_case(self.sweep / "ar0.5", "0.5", finished=False)  # pour interrupted
        write_case(self.sweep / "ar2.0", "2.0")
        (self.sweep / "ar2.0" / "analysis.json").write_text('{"packing": {}}')  # analysis cut short
        write_case(self.sweep / "ar1.0_r1")
        write_case(self.sweep / "report")  # not a case name
        result = run(self.sweep, self.dest)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(sorted(p.name for p in self.dest.iterdir()), ["ar1.0_r1"])
        self.assertIn("1 archived, 0 unchanged, 2 not finished", result.stdout)

    def test_with_packing_keeps_gzip_copies_that_decompress_to_the_originals(self):
        write_case(self.sweep / "ar2.5", "2.5")
        write_case(self.sweep / "ar1.0")
        result = run(self.sweep, self.dest, "--with-packing", "0.15,2.5")
        self.assertEqual(result.returncode, 0, result.stderr)
        for name in ("packing.csv", "contacts.csv"):
            packed = self.dest / "ar2.5" / (name + ".gz")
            self.assertEqual(gzip.decompress(packed.read_bytes()),
                             (self.sweep / "ar2.5" / name).read_bytes())
            self.assertFalse((self.dest / "ar1.0" / (name + ".gz")).exists())
        self.assertFalse((self.dest / "ar2.5" / "particle_measures.csv.gz").exists())
        # Deterministic bytes: a second archive elsewhere gives the same compressed files.
        other = self.root / "other"
        self.assertEqual(run(self.sweep, other, "--with-packing", "2.5").returncode, 0)
        self.assertEqual((other / "ar2.5" / "contacts.csv.gz").read_bytes(),
                         (self.dest / "ar2.5" / "contacts.csv.gz").read_bytes())

    def test_second_archive_rewrites_nothing_and_a_changed_case_is_replaced(self):
        write_case(self.sweep / "ar1.0", steps=1000)
        self.assertEqual(run(self.sweep, self.dest).returncode, 0)
        (self.dest / "ar1.0" / "marker").write_text("kept")
        result = run(self.sweep, self.dest)
        self.assertIn("0 archived, 1 unchanged", result.stdout)
        self.assertTrue((self.dest / "ar1.0" / "marker").exists())
        shutil.rmtree(self.sweep / "ar1.0")
        write_case(self.sweep / "ar1.0", steps=2000)  # the case was poured again
        result = run(self.sweep, self.dest)
        self.assertIn("1 archived, 0 unchanged", result.stdout)
        self.assertFalse((self.dest / "ar1.0" / "marker").exists())
        self.assertEqual(json.loads((self.dest / "ar1.0" / "summary.json").read_text())["steps"],
                         2000)

    def test_bad_arguments_are_refused_with_the_reason(self):
        result = run(self.root / "missing", self.dest)
        self.assertNotEqual(result.returncode, 0)
        self.assertIn("not a directory", result.stderr)
        self.sweep.mkdir()
        result = run(self.sweep, self.dest, "--with-packing", "1.0,abc")
        self.assertNotEqual(result.returncode, 0)
        self.assertIn("--with-packing: not a list of numbers", result.stderr)

    def test_force_network_by_hand_and_read_back_from_the_archive(self):
        # Box 0.1 m wide in x, d_p = 0.01 m, density 2000: m g = 2000 pi 1e-6 / 4 * 9.81 N.
        # Particle 2 sits across the periodic boundary from 1: its minimum image is at x = -0.002.
        case = self.sweep / "ar1.0"
        write_case(case, config_text="[particles]\ndensity = 2000.0\n")
        (case / "analysis.json").write_text(json.dumps(
            {"packing": {"packing_density": 0.64},
             "run": {"box_width_x_m": 0.1, "equivalent_diameter_m": 0.01}}))
        (case / "packing.csv").write_text("id,x,y,z\n1,0.004,0.0,0.02\n2,0.098,0.0,0.03\n")
        (case / "contacts.csv").write_text(
            "i,j,fn,ftx,fty,ftz\n1,2,3.0,0.0,4.0,0.0\n1,wall,9.0,0.0,0.0,0.0\n")
        weight = 2000.0 * math.pi * 0.01 ** 3 / 4.0 * 9.81
        expected = [(0.4, 2.0, -0.2, 3.0, 5.0 / weight)]
        for got, want in zip(force_network_segments(case), expected, strict=True):
            for g, w in zip(got, want):
                self.assertAlmostEqual(g, w, places=12)
        result = run(self.sweep, self.dest)  # 1.0 is in the default Fig. 13 set
        self.assertEqual(result.returncode, 0, result.stderr)
        archived = self.dest / "ar1.0"
        self.assertTrue((archived / "force_network.csv.gz").is_file())
        self.assertFalse((archived / "packing.csv").exists())
        for got, want in zip(force_network_segments(archived), expected, strict=True):
            for g, w in zip(got, want):
                self.assertAlmostEqual(g / w, 1.0, places=5)  # 6 significant digits kept
        # Not in the set: no network.
        result = run(self.sweep, self.root / "none", "--force-network", "0.5")
        self.assertFalse((self.root / "none" / "ar1.0" / "force_network.csv.gz").exists())

    @unittest.skipUnless(BINARY, "CYLPACK_BINARY not set (ctest sets it)")
    def test_restored_case_is_kept_as_done_by_the_sweep(self):
        config = subprocess.run([BINARY, "config", "--set", "particles.aspect_ratio=2.5",
                                 "--set", "run.seed=1"], capture_output=True, text=True, check=True)
        write_case(self.sweep / "ar2.5", config_text=config.stdout)
        self.assertEqual(run(self.sweep, self.dest).returncode, 0)
        restored = self.root / "restored"
        shutil.copytree(self.dest, restored)
        plan = subprocess.run([BINARY, "sweep", "--aspect-ratios", "2.5,3.0", "--dry-run",
                               "--out", str(restored)], capture_output=True, text=True)
        self.assertEqual(plan.returncode, 0, plan.stderr)
        states = {line.split(",")[0]: line.split(",")[4] for line in plan.stdout.splitlines()
                  if line.startswith("ar")}
        self.assertEqual(states, {"ar2.5": "done", "ar3.0": "fresh"})


if __name__ == "__main__":
    unittest.main()
