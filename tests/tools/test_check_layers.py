"""scripts/check_layers.py: the include check of ARCHITECTURE.md's layers.

On small source trees written here, each with one known fault (a module including one above it,
one including a module of its own layer, a folder that no layer names), the script must fail and
name that file and line; a tree whose includes all point down (own module, lower layers,
system and third-party headers) must pass; and so must cylpack's own src/.
"""
import os
import pathlib
import subprocess
import sys
import tempfile
import unittest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "scripts" / "check_layers.py"


def check(src):
    run = subprocess.run([sys.executable, str(SCRIPT), str(src)], capture_output=True, text=True)
    return run.returncode, run.stdout + run.stderr


class CheckLayers(unittest.TestCase):
    def tree(self, files):
        tmp = tempfile.TemporaryDirectory()
        self.addCleanup(tmp.cleanup)
        src = pathlib.Path(tmp.name) / "src"
        for module in ("geometry", "contact", "model", "engine", "io", "analysis", "sweep",
                       "mesh", "cli"):
            (src / module).mkdir(parents=True)
        for path, text in files.items():
            (src / path).parent.mkdir(parents=True, exist_ok=True)
            (src / path).write_text(text)
        return src

    def test_includes_pointing_down_pass(self):
        src = self.tree({
            "engine/simulation.cpp": '#include "engine/simulation.hpp"\n#include <vector>\n'
                                     '#include "contact/cylinder_cylinder.hpp"\n'
                                     '#include "model/gravity.hpp"\n#include <CLI/CLI.hpp>\n',
            "contact/cylinder_cylinder/strata.hpp": '#include "geometry/vec.hpp"\n',
            "cli/main.cpp": '#include "io/config.hpp"\n#include "mesh/bed_export.hpp"\n'
                            '#include "sweep/sweep_plan.hpp"\n',
            "analysis/rdf.cpp": '#include "io/run_reader.hpp"\n#include "nlohmann/json.hpp"\n',
        })
        status, out = check(src)
        self.assertEqual(status, 0, out)

    def test_an_include_from_above_fails_and_is_named(self):
        src = self.tree({"engine/simulation.cpp": '#include <cmath>\n\n#include "io/config.hpp"\n'})
        status, out = check(src)
        self.assertEqual(status, 1, out)
        self.assertIn(os.path.join("engine", "simulation.cpp") + ":3: engine includes io, a "
                      "module above it", out)

    def test_a_header_in_a_subfolder_counts_for_its_module(self):
        src = self.tree({"contact/cylinder_cylinder/rim.hpp": '#include "model/hertz_mindlin.hpp"\n'})
        status, out = check(src)
        self.assertEqual(status, 1, out)
        self.assertIn("rim.hpp:1: contact includes model", out)

    def test_modules_of_one_layer_do_not_include_each_other(self):
        src = self.tree({"mesh/bed_mesh.hpp": '#include "analysis/structure.hpp"\n'})
        status, out = check(src)
        self.assertEqual(status, 1, out)
        self.assertIn("bed_mesh.hpp:1: mesh includes analysis, a module of its own layer", out)

    def test_a_module_without_a_layer_fails(self):
        src = self.tree({"fluid/drag.hpp": '#include "geometry/vec.hpp"\n'})
        status, out = check(src)
        self.assertEqual(status, 1, out)
        self.assertIn("the module fluid has no layer", out)

    def test_cylpack_itself_passes(self):
        status, out = check(ROOT / "src")
        self.assertEqual(status, 0, out)


if __name__ == "__main__":
    unittest.main()
