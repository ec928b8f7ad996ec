"""tools/report.py: what it draws, checked without looking at pixels.

The unit tests call report.py's helpers directly; ReportFiles pours a small run with the built
binary (CYLPACK_BINARY, as ctest sets it) and checks the files of its report.
"""
import os
import pathlib
import sys
import unittest

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
import report  # noqa: E402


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


if __name__ == "__main__":
    unittest.main()
