"""`cylpack report` on run files it cannot use (issue 26, defect 9), through the built binary.

A damaged contacts.csv (cut in the middle of a row) under an analysis.json that is newer, so that
the analysis is not made again and tools/report.py reads the damaged file itself: one line naming
the file, exit 2, no Python traceback. A pour too short for any inter-particle contact
(run.max_steps=50 in a small box), whose force_profile.csv has only its header: the report is
written, the force profile an empty plot that says so. A disk that fills up while the report is
written: one line naming the file, exit 1, and no partial file.
"""
import os
import pathlib
import subprocess
import sys
import tempfile
import time
import unittest

from debian_python import matplotlib_or_reexec

matplotlib = matplotlib_or_reexec(__file__)  # report.py draws the plots

ROOT = pathlib.Path(__file__).resolve().parents[2]
BINARY = os.environ.get("CYLPACK_BINARY") or (
    str(ROOT / "build" / "cylpack") if (ROOT / "build" / "cylpack").exists() else None)

POUR = ["pour", "--set", "particles.count=60", "--set", "box.width_x=0.035",
        "--set", "box.width_y=0.035", "--set", "box.height=0.3",
        "--set", "output.vtk_frames=false", "--threads", "1", "--no-report"]


def cylpack(*args):
    return subprocess.run([BINARY, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          text=True, env=dict(os.environ, OMP_WAIT_POLICY="passive"))


@unittest.skipIf(BINARY is None, "no cylpack binary (set CYLPACK_BINARY)")
@unittest.skipIf(matplotlib is None, "no matplotlib")
class ReportInputs(unittest.TestCase):
    def setUp(self):
        self.scratch = tempfile.TemporaryDirectory(prefix="cylpack_report_inputs_")
        self.addCleanup(self.scratch.cleanup)

    def pour(self, name, *settings):
        run = os.path.join(self.scratch.name, name)
        result = cylpack(*POUR, *settings, "--out", run)
        self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
        return run

    def test_damaged_contacts_under_a_newer_analysis_is_one_line_and_exit_2(self):
        run = self.pour("damaged", "--set", "run.max_time=0.5")
        contacts = os.path.join(run, "contacts.csv")
        with open(contacts) as f:
            lines = f.read().splitlines(keepends=True)
        self.assertGreater(len(lines), 3)
        # Cut in the middle of the second row, as a disk that filled up while writing would.
        with open(contacts, "w") as f:
            f.write(lines[0] + lines[1] + lines[2][: len(lines[2]) // 2] + "\n")
        later = time.time() + 10
        os.utime(os.path.join(run, "analysis.json"), (later, later))

        result = cylpack("report", "--no-render", run)
        self.assertEqual(result.returncode, 2, result.stdout + result.stderr)
        self.assertNotIn("Traceback", result.stderr)
        errors = [line for line in result.stderr.splitlines() if "warning" not in line]
        self.assertEqual(len(errors), 1, result.stderr)
        self.assertIn("contacts.csv:3", errors[0])
        self.assertIn("damaged or cut short", errors[0])

    def test_header_only_force_profile_is_an_empty_plot_with_a_note(self):
        run = self.pour("short", "--set", "run.max_steps=50")
        with open(os.path.join(run, "force_profile.csv")) as f:
            self.assertEqual(len(f.read().splitlines()), 1, "expected the header only")

        result = cylpack("report", "--no-render", run)
        self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
        self.assertNotIn("Traceback", result.stderr)
        self.assertTrue(os.path.exists(os.path.join(run, "report", "force_profile.png")))
        with open(os.path.join(run, "report", "index.html")) as f:
            self.assertIn("No inter-particle contacts: force_profile.csv has no rows", f.read())

    def test_disk_full_in_the_report_is_one_line_exit_1_and_no_partial_file(self):
        # A full disk, simulated without root: the report writes each file through "<name>.tmp",
        # and one of them (a plot, then a POV-Ray scene) is a symbolic link to /dev/full, where
        # every write fails with ENOSPC. The file is not written, nor left half, nor its .tmp.
        for name in ("rdf.png", "bed_side.pov"):
            with self.subTest(name=name):
                run = self.pour("full_" + name, "--set", "run.max_time=0.5")
                report = os.path.join(run, "report")
                os.makedirs(report)
                os.symlink("/dev/full", os.path.join(report, name + ".tmp"))

                result = cylpack("report", "--no-render", run)
                self.assertEqual(result.returncode, 1, result.stdout + result.stderr)
                self.assertNotIn("Traceback", result.stderr)
                self.assertIn("cylpack report: cannot write %s: No space left on device"
                              % os.path.join(report, name + ".tmp"), result.stderr)
                names = os.listdir(report)
                self.assertFalse([n for n in names if n.endswith(".tmp")], names)
                self.assertNotIn(name, names)
                self.assertNotIn("index.html", names)

if __name__ == "__main__":
    unittest.main()
