"""render_bed.render: a picture that POV-Ray writes itself is never left partial under its name.

POV-Ray writes its PNG as it renders. render() must have it render into a temporary name in the
report folder and rename the whole file into place, so that an interrupted or failed render
leaves no partial PNG under the final name, nor a temporary file, and an earlier report's
picture stays whole. A stand-in for povray (a script given as render's povray) records what it
was asked to write and whether the final PNG existed while it ran, and either writes a valid
PNG or half of one and fails. The run is three particles and a contact written by hand.
"""
import os
import pathlib
import stat
import sys
import tempfile
import textwrap
import unittest

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
import render_bed  # noqa: E402

FAKE_POVRAY = textwrap.dedent('''\
    #!/usr/bin/env python3
    # Stand-in for povray: writes +O<file> (a W x H white PNG, or half of one and exit 1 when
    # FAKE_POVRAY_FAIL is set) and appends "<+O name> <final PNG existed>" to FAKE_POVRAY_LOG.
    import os, struct, sys, zlib
    args = {a[:2]: a[2:] for a in sys.argv[1:] if a[:1] == "+"}
    out, scene = args["+O"], args["+I"]
    final = scene[:-len(".pov")] + ".png"
    with open(os.environ["FAKE_POVRAY_LOG"], "a") as log:
        log.write("%s %d\\n" % (out, os.path.exists(final)))
    w, h = int(args["+W"]), int(args["+H"])
    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data
                + struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff))
    raw = b"".join(b"\\x00" + b"\\xff\\xff\\xff" * w for _ in range(h))
    png = (b"\\x89PNG\\r\\n\\x1a\\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
           + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
    with open(out, "wb") as f:
        f.write(png[:len(png) // 2] if os.environ.get("FAKE_POVRAY_FAIL") else png)
    sys.exit(1 if os.environ.get("FAKE_POVRAY_FAIL") else 0)
''')

PACKING = ("id,x,y,z,qw,qx,qy,qz,R,L,vx,vy,vz,wx,wy,wz\n"
           "0,0.01,0.01,0.005,1,0,0,0,0.005,0.01,0,0,0,0,0,0\n"
           "1,0.02,0.01,0.005,1,0,0,0,0.005,0.01,0,0,0,0,0,0\n"
           "2,0.01,0.01,0.0149,1,0,0,0,0.005,0.01,0,0,0,0,0,0\n")
CONTACTS = ("i,j,partner,scenario,overlap,nx,ny,nz,px,py,pz,fn,ftx,fty,ftz,wall\n"
            "0,2,particle,face-face,1e-4,0,0,1,0.01,0.01,0.00995,0.5,0,0,0,\n"
            "0,-1,wall,face-face,1e-5,0,0,-1,0.01,0.01,0,1.0,0,0,0,floor\n")


class RenderIsAtomic(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        base = self.tmp.name
        self.run_dir = os.path.join(base, "run")
        self.out = os.path.join(self.run_dir, "report")
        os.makedirs(self.out)
        with open(os.path.join(self.run_dir, "packing.csv"), "w") as f:
            f.write(PACKING)
        with open(os.path.join(self.run_dir, "contacts.csv"), "w") as f:
            f.write(CONTACTS)
        self.povray = os.path.join(base, "povray")
        with open(self.povray, "w") as f:
            f.write(FAKE_POVRAY)
        os.chmod(self.povray, os.stat(self.povray).st_mode | stat.S_IEXEC)
        self.log = os.path.join(base, "povray.log")
        os.environ["FAKE_POVRAY_LOG"] = self.log
        os.environ.pop("FAKE_POVRAY_FAIL", None)

    def tearDown(self):
        os.environ.pop("FAKE_POVRAY_LOG", None)
        os.environ.pop("FAKE_POVRAY_FAIL", None)
        self.tmp.cleanup()

    def render(self):
        return render_bed.render(self.run_dir, self.out, (0.04, 0.04), 0.01,
                                 povray=self.povray, log=lambda line: None)

    def calls(self):
        with open(self.log) as f:
            return [line.split() for line in f]

    def leftovers(self):
        return [n for n in os.listdir(self.out) if ".tmp" in n]

    def test_renders_into_a_temporary_name_beside_the_picture(self):
        pictures = self.render()
        rendered = [p for p in pictures if p["png"]]
        self.assertTrue(rendered, pictures)
        calls = self.calls()
        self.assertEqual(len(calls), len(rendered))
        for (name, existed), picture in zip(calls, rendered):
            # A name of its own in the report folder (povray runs there), not the picture's.
            self.assertNotEqual(name, picture["png"])
            self.assertEqual(os.path.dirname(name), "")
            self.assertTrue(name.endswith(".png"), name)
            self.assertEqual(existed, "0", name)
            final = os.path.join(self.out, picture["png"])
            with open(final, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n", final)
        self.assertEqual(self.leftovers(), [])

    def test_a_failed_render_leaves_no_partial_picture(self):
        os.environ["FAKE_POVRAY_FAIL"] = "1"
        pictures = self.render()
        self.assertTrue(self.calls())
        self.assertTrue(all(p["png"] is None and p["note"] for p in pictures if p["pov"]),
                        pictures)
        pngs = [n for n in os.listdir(self.out) if n.endswith(".png")]
        self.assertEqual(pngs, [])
        self.assertEqual(self.leftovers(), [])

    def test_a_failed_render_keeps_the_earlier_picture_whole(self):
        earlier = {}
        for name, _, _, _, _ in render_bed.picture_specs(
                render_bed.read_particles(self.run_dir), render_bed.read_contacts(self.run_dir),
                (0.04, 0.04), 0.01):
            earlier[name + ".png"] = b"an earlier report's picture of " + name.encode()
            with open(os.path.join(self.out, name + ".png"), "wb") as f:
                f.write(earlier[name + ".png"])
        os.environ["FAKE_POVRAY_FAIL"] = "1"
        self.render()
        for png, content in earlier.items():
            with open(os.path.join(self.out, png), "rb") as f:
                self.assertEqual(f.read(), content, png)
        self.assertEqual(self.leftovers(), [])


if __name__ == "__main__":
    unittest.main()
