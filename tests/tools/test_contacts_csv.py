"""contacts.csv with a numeric j: what a pour writes, and the tools reading it in both forms.

A small pour by the built binary (ctest names it in CYLPACK_BINARY) is read with Python's csv
module: j must be an integer in every row, -1 exactly in the rows whose partner is the wall, and
those rows must be floor contacts (contact point at z = 0 within the overlap, normal straight
down into the floor, DESIGN.md's sign convention). The same run with its contacts.csv rewritten by
hand in the older form (j = `wall`, no partner or wall columns) must give the tools
(tools/contacts_csv.py, render_bed.py, sweep_cases.py, contact_distances.py,
face_face_tolerance.py) and `cylpack analyze` the same results as the current form. A
hand-written older file is read too, and rows whose columns disagree are refused.
"""
import csv
import io
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import unittest

ROOT = pathlib.Path(__file__).resolve().parents[2]
TOOLS = ROOT / "tools"
sys.path.insert(0, str(TOOLS))
import contact_distances  # noqa: E402
import contacts_csv  # noqa: E402
import render_bed  # noqa: E402
import sweep_cases  # noqa: E402

BINARY = os.environ.get("CYLPACK_BINARY") or (
    str(ROOT / "build" / "cylpack") if (ROOT / "build" / "cylpack").exists() else None)

COUNT = 60
# 60 cylinders of L/D 0.5 poured into a 3.5 cm box from at most 30 cm: after 0.5 s of simulated
# time a bed about 6 d_p high lies on the floor (both kinds of row, and a slab to analyse), in a
# few seconds.
POUR = ["pour", "--set", "particles.count=%d" % COUNT, "--set", "particles.aspect_ratio=0.5",
        "--set", "box.width_x=0.035", "--set", "box.width_y=0.035", "--set", "box.height=0.3",
        "--set", "run.max_time=0.5", "--set", "run.checkpoint_interval=0",
        "--set", "output.vtk_frames=false", "--set", "output.surface_mesh=false",
        "--threads", "1", "--seed", "2", "--no-report"]

OLD_HEADER = "i,j,scenario,overlap,nx,ny,nz,px,py,pz,fn,ftx,fty,ftz"


def older_form(text):
    """A current-form contacts.csv text rewritten by hand in the older form."""
    rows = list(csv.DictReader(io.StringIO(text)))
    out = [OLD_HEADER]
    for r in rows:
        j = "wall" if r["partner"] == "wall" else r["j"]
        out.append(",".join([r["i"], j] + [r[k] for k in OLD_HEADER.split(",")[2:]]))
    return "\n".join(out) + "\n"


@unittest.skipIf(BINARY is None, "no cylpack binary (set CYLPACK_BINARY)")
class PouredContacts(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = pathlib.Path(tempfile.mkdtemp(prefix="cylpack_contacts_csv_"))
        cls.current = cls.tmp / "current"
        result = subprocess.run([BINARY, *POUR, "--out", str(cls.current)], capture_output=True,
                                text=True)
        if result.returncode != 0:
            raise RuntimeError("pour failed:\n" + result.stdout + result.stderr)
        cls.text = (cls.current / "contacts.csv").read_text()
        cls.old = cls.tmp / "older"
        shutil.copytree(cls.current, cls.old)
        (cls.old / "contacts.csv").write_text(older_form(cls.text))
        with open(cls.current / "contacts.csv", newline="") as f:
            cls.rows = list(csv.DictReader(f))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_j_is_an_integer_in_every_row(self):
        self.assertEqual(self.text.splitlines()[0],
                         "i,j,partner,scenario,overlap,nx,ny,nz,px,py,pz,fn,ftx,fty,ftz,wall")
        partners = {r["partner"] for r in self.rows}
        self.assertEqual(partners, {"particle", "wall"}, "the pour should have both kinds")
        for n, r in enumerate(self.rows, start=2):
            j = int(r["j"])  # raises on `wall` or any other text
            self.assertEqual(j == -1, r["partner"] == "wall", "line %d: %r" % (n, r))
            if r["partner"] == "particle":
                self.assertTrue(0 <= j < COUNT and j != int(r["i"]), "line %d: %r" % (n, r))
                self.assertEqual(r["wall"], "", "line %d" % n)
            else:
                self.assertEqual(r["wall"], "floor", "line %d" % n)

    def test_wall_rows_are_floor_contacts(self):
        walls = [r for r in self.rows if r["j"] == "-1"]
        self.assertGreater(len(walls), 0)
        for r in walls:
            self.assertTrue(r["scenario"].endswith("-plane"), r)
            self.assertAlmostEqual(float(r["nz"]), -1.0, places=12, msg=r)
            self.assertLessEqual(abs(float(r["pz"])), float(r["overlap"]), r)
        for r in self.rows:
            if r["j"] != "-1":
                self.assertFalse(r["scenario"].endswith("-plane"), r)

    def test_both_forms_read_alike(self):
        current = contacts_csv.read_contacts(self.current / "contacts.csv")
        older = contacts_csv.read_contacts(self.old / "contacts.csv")
        self.assertEqual(len(current), len(self.rows))
        for c, o, raw in zip(current, older, self.rows):
            self.assertEqual(c["j"], int(raw["j"]))
            self.assertEqual(o["j"], c["j"])
            self.assertEqual((o["partner"], o["wall"]), (c["partner"], c["wall"]))
            for key in OLD_HEADER.split(",")[2:] + ["i"]:
                self.assertEqual(o[key], c[key])

    def test_render_bed_draws_the_same_force_network(self):
        widths = (0.035, 0.035)
        specs = {}
        for name, run in (("current", self.current), ("older", self.old)):
            specs[name] = render_bed.picture_specs(render_bed.read_particles(str(run)),
                                                   render_bed.read_contacts(str(run)), widths, 1.0)
        self.assertEqual(specs["current"], specs["older"])
        network = [s for s in specs["current"] if s[0] == "force_network_side"]
        self.assertEqual(len(network), 1)
        # One stick per contact, a wall contact's from the centre to its contact point.
        body = network[0][2]
        self.assertEqual(body.count("cylinder {"), len(self.rows))
        for r in self.rows:
            if r["partner"] == "wall":
                point = render_bed.pov_vector(float(r["px"]), float(r["py"]), float(r["pz"]))
                self.assertTrue(", %s," % point in body, "no stick ends at the floor contact "
                                "point %s of particle %s" % (point, r["i"]))

    def test_sweep_tools_see_the_same_pairs(self):
        pairs = sum(r["partner"] == "particle" for r in self.rows)
        current = sweep_cases.force_network_segments(self.current)
        self.assertEqual(len(current), pairs)
        self.assertEqual(sweep_cases.force_network_segments(self.old), current)
        unit = 0.5 * 0.01 * 0.5 ** (-1.0 / 3.0)  # L = D L/D = d_p (L/D)^(2/3) < D
        distances = contact_distances.distances(self.current, unit)
        self.assertEqual(sum(len(v) for v in distances.values()), pairs)
        self.assertEqual(contact_distances.distances(self.old, unit), distances)

    def test_face_face_tolerance_prints_the_same(self):
        outputs = []
        for run in (self.current, self.old):
            result = subprocess.run([sys.executable, str(TOOLS / "face_face_tolerance.py"),
                                     str(run)], capture_output=True, text=True)
            self.assertEqual(result.returncode, 0, result.stderr)
            outputs.append(result.stdout)
        pairs = sum(r["partner"] == "particle" for r in self.rows)
        self.assertIn("1 runs, %d particle-particle contacts" % pairs, outputs[0])
        self.assertEqual(outputs[0], outputs[1])

    def test_analyze_reads_the_older_form_alike(self):
        analyses = []
        for run in (self.current, self.old):
            result = subprocess.run([BINARY, "analyze", str(run), "--threads", "1"],
                                    capture_output=True, text=True)
            self.assertEqual(result.returncode, 0, result.stderr)
            analysis = json.loads((run / "analysis.json").read_text())
            del analysis["timing"]["analysis_s"], analysis["run"]["directory"]  # not the files'
            analyses.append(analysis)
        self.assertGreater(analyses[0]["run"]["wall_contact_count"], 0)
        self.assertEqual(analyses[0]["run"]["wall_contact_count"],
                         sum(r["partner"] == "wall" for r in self.rows))
        self.assertEqual(analyses[0], analyses[1])


class HandWrittenFiles(unittest.TestCase):
    OLDER = (OLD_HEADER + "\n"
             "0,3,face-face,1e-6,0,0,1,0.01,0.02,0.03,2.5,0.1,0,0\n"
             "2,wall,edge-plane,2e-6,0,0,-1,0.04,0.05,0,7,0,0.2,0\n")

    def test_older_form_reads_as_the_current_one(self):
        rows = contacts_csv.contact_rows(io.StringIO(self.OLDER))
        self.assertEqual([(r["i"], r["j"], r["partner"], r["wall"]) for r in rows],
                         [("0", 3, "particle", ""), ("2", -1, "wall", "floor")])
        self.assertEqual(rows[1]["fn"], "7")

    def test_rows_at_odds_are_refused_with_their_line(self):
        header = "i,j,partner,scenario,overlap,nx,ny,nz,px,py,pz,fn,ftx,fty,ftz,wall\n"
        good = "0,3,particle,face-face,0,0,0,1,0,0,0,1,0,0,0,\n"
        for bad, what in (("0,-1,particle,face-plane,0,0,0,-1,0,0,0,1,0,0,0,floor", "partner"),
                          ("0,3,wall,face-face,0,0,0,1,0,0,0,1,0,0,0,", "partner"),
                          ("0,-1,wall,face-plane,0,0,0,-1,0,0,0,1,0,0,0,", "names no wall"),
                          ("0,-1,wall,face-plane,0,0,0,-1,0,0,0,1,0,0,0,roof", "names no wall"),
                          ("0,3,particle,face-face,0,0,0,1,0,0,0,1,0,0,0,floor", "particle-"),
                          ("0,-2,particle,face-face,0,0,0,1,0,0,0,1,0,0,0,", "no particle id"),
                          ("0,x,particle,face-face,0,0,0,1,0,0,0,1,0,0,0,", "neither")):
            with self.assertRaises(ValueError, msg=bad) as caught:
                contacts_csv.contact_rows(io.StringIO(header + good + bad + "\n"), "c.csv")
            self.assertIn("c.csv:3", str(caught.exception))
            self.assertIn(what, str(caught.exception))

    def test_every_contract_wall_name_reads(self):
        header = "i,j,partner,scenario,overlap,nx,ny,nz,px,py,pz,fn,ftx,fty,ftz,wall\n"
        for name in ("floor", "x0", "x1", "y0", "y1", "tube", "mesh:17"):
            row = "0,-1,wall,face-plane,0,0,0,-1,0,0,0,1,0,0,0,%s\n" % name
            (parsed,) = contacts_csv.contact_rows(io.StringIO(header + row))
            self.assertEqual((parsed["j"], parsed["wall"]), (-1, name))


if __name__ == "__main__":
    unittest.main()
