"""tools/cylpack_constants.py against the C++: each constant the tools share with the engine has
the value of its one C++ definition, read from the header's text, and no tool, bench script or
other source file spells a value of its own."""
import pathlib
import re
import sys
import unittest

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
import cylpack_constants  # noqa: E402


class Constants(unittest.TestCase):
    def test_gravity_is_the_engines(self):
        header = (ROOT / "src" / "model" / "gravity.hpp").read_text()
        match = re.search(r"constexpr double standard_gravity = ([0-9.eE+-]+);", header)
        self.assertIsNotNone(match, header)
        self.assertEqual(cylpack_constants.GRAVITY, float(match.group(1)))

    def test_no_script_has_a_gravity_of_its_own(self):
        scripts = (sorted((ROOT / "tools").glob("*.py")) + sorted((ROOT / "bench").rglob("*.py"))
                   + sorted((ROOT / "src").rglob("*.?pp")))
        for script in scripts:
            if script.name in ("cylpack_constants.py", "gravity.hpp"):
                continue
            for number, line in enumerate(script.read_text().splitlines(), 1):
                code = line.split("#")[0]
                self.assertNotRegex(code, r"\b9\.8(1|0665)\b", "%s:%d" % (script, number))


if __name__ == "__main__":
    unittest.main()
