"""tools/report.py: what it draws, checked without looking at pixels.

The unit tests call report.py's helpers directly; ReportFiles pours a small run with the built
binary (CYLPACK_BINARY, as ctest sets it) and checks the files of its report.
"""
import glob
import hashlib
import html.parser
import json
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

from debian_python import matplotlib_or_reexec

matplotlib = matplotlib_or_reexec(__file__)  # report.py draws the plots checked here

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
import render_bed  # noqa: E402
import report  # noqa: E402

BINARY = os.environ.get("CYLPACK_BINARY") or (
    str(ROOT / "build" / "cylpack") if (ROOT / "build" / "cylpack").exists() else None)
POUR = ["pour", "--set", "particles.count=60", "--set", "particles.aspect_ratio=0.4",
        "--set", "run.seed=3", "--set", "box.width_x=0.035", "--set", "box.width_y=0.035",
        "--set", "box.height=0.3", "--set", "run.max_time=0.5", "--threads", "1",
        "--no-report"]


class Links(html.parser.HTMLParser):
    """Every href and src of a page."""

    def __init__(self):
        super().__init__()
        self.links = []

    def handle_starttag(self, tag, attrs):
        self.links += [v for k, v in attrs if k in ("href", "src") and v]


class Words(unittest.TestCase):
    def test_both_form_is_explained(self):
        self.assertEqual(report.chi_form_words("both"), "prolate form")
        self.assertIn("neither prolate nor oblate", report.chi_form_words("both", long=True))
        self.assertEqual(report.chi_form_words("oblate"), "oblate form")


class StackBars(unittest.TestCase):
    def test_groups_centred_on_the_integer_size(self):
        for levels in (1, 2, 3, 4):
            width, offsets = report.stack_bar_offsets(levels)
            self.assertAlmostEqual(sum(offsets), 0.0)
            self.assertAlmostEqual(offsets[-1] + 0.5 * width, 0.4)
            self.assertAlmostEqual(offsets[0] - 0.5 * width, -0.4)


class RdfMarkers(unittest.TestCase):
    def test_coinciding_markers_share_one_label(self):
        markers = report.rdf_markers(1.0, (0.0, 5.0))
        self.assertEqual(markers, [(1.0, "min(D, L) = (D+L)/2 = max(D, L)")])

    def test_distinct_markers_keep_their_labels(self):
        markers = report.rdf_markers(2.0, (0.0, 5.0))
        self.assertEqual([m[1] for m in markers], ["min(D, L)", "(D+L)/2", "max(D, L)"])
        self.assertEqual([m[0] for m in markers], [1.0, 1.5, 2.0])
        self.assertEqual(report.rdf_markers(0.5, (0.0, 5.0)), markers)

    def test_markers_outside_the_range_are_left_out(self):
        self.assertEqual(report.rdf_markers(4.0, (0.0, 3.0)), [(1.0, "min(D, L)"),
                                                              (2.5, "(D+L)/2")])


@unittest.skipUnless(BINARY, "CYLPACK_BINARY not set and no build/cylpack (ctest sets it)")
@unittest.skipIf(matplotlib is None, "matplotlib is not installed: no plots to check")
class ReportFiles(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.run_dir = os.path.join(cls.tmp.name, "run")
        pour = subprocess.run([BINARY, *POUR, "--out", cls.run_dir], capture_output=True,
                              text=True)
        if pour.returncode != 0:
            raise AssertionError("pour failed: " + pour.stdout + pour.stderr)
        report_run = subprocess.run([BINARY, "report", cls.run_dir], capture_output=True,
                                    text=True)
        if report_run.returncode != 0:
            raise AssertionError("report failed: " + report_run.stdout + report_run.stderr)
        cls.out = os.path.join(cls.run_dir, "report")
        with open(os.path.join(cls.out, "index.html")) as f:
            cls.page = f.read()
        parser = Links()
        parser.feed(cls.page)
        cls.links = parser.links

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def plot_names(self):
        return sorted(os.path.basename(p)[:-4] for p in glob.glob(os.path.join(self.out, "*.svg")))

    def test_every_plot_in_three_formats_linked(self):
        names = self.plot_names()
        self.assertGreaterEqual(len(names), 10, names)
        for name in names:
            for ext in report.FORMATS:
                path = os.path.join(self.out, name + "." + ext)
                self.assertTrue(os.path.getsize(path) > 0, path)
                self.assertIn(name + "." + ext, self.links)

    def test_png_at_200_dpi(self):
        # pHYs chunk of the PNG: pixels per metre, 200 dpi = 7874 px/m.
        with open(os.path.join(self.out, "rdf.png"), "rb") as f:
            data = f.read()
        at = data.index(b"pHYs")
        x = int.from_bytes(data[at + 4:at + 8], "big")
        self.assertAlmostEqual(x * 0.0254, report.PNG_DPI, delta=0.5)

    def test_svg_text_is_text(self):
        for name in self.plot_names():
            with open(os.path.join(self.out, name + ".svg")) as f:
                svg = f.read()
            self.assertIn("<text", svg, name)

    def test_provenance(self):
        with open(os.path.join(self.run_dir, "summary.json")) as f:
            summary = json.load(f)
        with open(os.path.join(self.run_dir, "config.toml"), "rb") as f:
            digest = hashlib.sha256(f.read()).hexdigest()
        self.assertTrue(summary["source_revision"])
        self.assertIn("source revision <code>%s</code>" % summary["source_revision"], self.page)
        self.assertIn("cylpack %s," % summary["cylpack_version"], self.page)
        self.assertIn("seed 3.", self.page)
        self.assertIn("SHA-256 <code>%s</code>" % digest, self.page)
        self.assertIn("../config.toml", self.links)

    def test_links_to_the_log_and_the_paraview_files(self):
        for name in ("log.txt", "particles.pvd", "contacts.pvd", "surfaces.vtp"):
            self.assertTrue(os.path.exists(os.path.join(self.run_dir, name)), name)
            self.assertIn("../" + name, self.links)
        self.assertIn("File &gt; Open particles.pvd", self.page)
        # The recipe is the README's.
        readme = " ".join((ROOT / "README.md").read_text().split())
        for words in ("3D Glyphs", "Orientation Mode *Quaternion*", "`orientation`",
                      "Vector Components* on `size` (D, D, L)", "90° about x"):
            self.assertIn(words, readme)
        for words in ("3D Glyphs", "Orientation Mode Quaternion on the array orientation",
                      "Vector Components on size (D, D, L)", "90° about x"):
            self.assertIn(words, self.page)

    def test_no_unexplained_abbreviations(self):
        """Neither the plots' text nor the page use the scenario abbreviations, "std" or
        "both form"."""
        banned = re.compile(r"\b(?:ff|fb|fe|bb|be|ee|std)\b|both form")
        texts = {"index.html": re.sub(r"<[^>]+>", " ", self.page.split("</style>", 1)[1])}
        for name in self.plot_names():
            with open(os.path.join(self.out, name + ".svg")) as f:
                svg = f.read()
            texts[name + ".svg"] = " ".join(re.findall(r"<text[^>]*>(.*?)</text>", svg, re.S))
        self.assertIn("face–band", texts["index.html"])
        self.assertIn("face–band", texts["scenario_fractions.svg"])
        for name, text in texts.items():
            self.assertIsNone(banned.search(text), "%s: %r" % (name, text))

    @unittest.skipIf(shutil.which("povray") is None, "povray is not installed: no renders")
    def test_coloured_pictures_hold_their_colour_bar(self):
        """A coloured render gets a strip under it for its colour bar; the stacks' picture
        (one colour per stack, no scale) does not."""
        for name, bar in (("bed_side", True), ("bed_below", True),
                          ("force_network_side", True), ("stacks_side", False)):
            with open(os.path.join(self.out, name + ".pov")) as f:
                w, h = map(int, re.search(r"\+W(\d+) \+H(\d+)", f.read()).groups())
            with open(os.path.join(self.out, name + ".png"), "rb") as f:
                head = f.read(24)
            size = (int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big"))
            if bar:
                self.assertEqual(size, (max(w, render_bed.MIN_WIDTH_PX),
                                        h + render_bed.COLOUR_BAR_PX), name)
            else:
                self.assertEqual(size, (w, h), name)


if __name__ == "__main__":
    unittest.main()
