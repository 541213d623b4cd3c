"""Tests of boards/sitl/plot/plot_flight.py on a synthetic log written by FlightLog.

Run by ctest: /usr/bin/python3 test_plot_flight.py PLOT_SCRIPT CSV WORK_DIR
"""
import os
import struct
import subprocess
import sys
import unittest

PLOT, CSV, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
PNGS = ["path.png", "attitude.png", "tilt.png", "thrust.png"]


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG"
    assert head[12:16] == b"IHDR"
    return struct.unpack(">II", head[16:24])


def run(*args):
    return subprocess.run([sys.executable, PLOT, *args], capture_output=True, text=True)


class PlotFlight(unittest.TestCase):
    def test_one_log(self):
        out = os.path.join(WORK, "one")
        r = run("--out", out, f"zero_tilt={CSV}")
        self.assertEqual(r.returncode, 0, r.stderr)
        for name in PNGS:
            w, h = png_size(os.path.join(out, name))
            self.assertGreater(w, 500, name)
            self.assertGreater(h, 300, name)

    def test_several_logs_get_one_panel_each(self):
        one = os.path.join(WORK, "one_b")
        three = os.path.join(WORK, "three")
        self.assertEqual(run("--out", one, f"a={CSV}").returncode, 0)
        r = run("--out", three, f"a={CSV}", f"b={CSV}", f"c={CSV}")
        self.assertEqual(r.returncode, 0, r.stderr)
        # Three panels are laid out in two rows of two: taller and wider than the single panel.
        w1, h1 = png_size(os.path.join(one, "attitude.png"))
        w3, h3 = png_size(os.path.join(three, "attitude.png"))
        self.assertGreater(w3, w1)
        self.assertGreater(h3, h1)

    def test_bad_arguments(self):
        r = run("--out", os.path.join(WORK, "bad"), "no_equals_sign")
        self.assertEqual(r.returncode, 2)
        self.assertIn("expected LABEL=CSV", r.stderr)
        r = run("--out", os.path.join(WORK, "bad"), "a=/nonexistent/log.csv")
        self.assertEqual(r.returncode, 2)
        self.assertIn("no such file", r.stderr)
        bad = os.path.join(WORK, "not_a_log.csv")
        with open(bad, "w") as f:
            f.write("a,b\n1,2\n")
        r = run("--out", os.path.join(WORK, "bad"), f"a={bad}")
        self.assertEqual(r.returncode, 2)
        self.assertIn("missing columns", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(WORK, "bad", "path.png")))


if __name__ == "__main__":
    os.makedirs(WORK, exist_ok=True)
    unittest.main(argv=[sys.argv[0]], verbosity=2)
