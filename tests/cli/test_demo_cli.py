"""The main job, `shotpaint demo`, run once as a user runs it.

It makes the toothbrush, paints its grip, splits it in skin mode and writes
STEP, 3MF, STL, a report and two pictures. The tests check the report's
numbers against the issue's targets, read the pictures' pixels, open the STEP
in the real FreeCAD and read the painted 3MF back with `shotpaint info`.
"""
import json
import os
import shutil
import struct
import subprocess
import tempfile
import unittest
import zlib

import prusaslicer
from test_cli import run

FREECADCMD = "/usr/bin/freecadcmd"
CHECK_STEP = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "freecad",
                          "check_step_bodies.py")
GRIP_BLUE = (32, 96, 192)  # the demo's materials
SOFT_ORANGE = (230, 120, 40)


def read_png(path):
    """(width, height, rows of (r, g, b)) of an 8-bit RGB or RGBA PNG."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(path + ": not a PNG")
    at, idat, header = 8, b"", None
    while at < len(data):
        length, kind = struct.unpack(">I4s", data[at:at + 8])
        body = data[at + 8:at + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        at += 12 + length
    width, height, depth, color_type = header[:4]
    if depth != 8 or color_type not in (2, 6):
        raise ValueError("%s: colour type %d, depth %d not handled" % (path, color_type, depth))
    channels = 3 if color_type == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, previous = [], bytearray(stride)
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            left = line[i - channels] if i >= channels else 0
            up = previous[i]
            corner = previous[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + left) & 255
            elif kind == 2:
                line[i] = (line[i] + up) & 255
            elif kind == 3:
                line[i] = (line[i] + (left + up) // 2) & 255
            elif kind == 4:
                p = left + up - corner
                pa, pb, pc = abs(p - left), abs(p - up), abs(p - corner)
                line[i] = (line[i] + (left if pa <= pb and pa <= pc else up if pb <= pc else corner)) & 255
        rows.append([tuple(line[x * channels:x * channels + 3]) for x in range(width)])
        previous = line
    return width, height, rows


def share_near(rows, rgb, tolerance=60):
    """Fraction of pixels within `tolerance` (per channel sum) of `rgb`, lit or in shade."""
    hits = total = 0
    for row in rows[::4]:
        for p in row[::4]:
            total += 1
            # Shading scales a colour: compare the hue, i.e. the colour scaled to rgb's brightness.
            s = sum(p)
            if s == 0:
                continue
            scaled = [c * sum(rgb) / s for c in p]
            if sum(abs(a - b) for a, b in zip(scaled, rgb)) <= tolerance and s > 0.3 * sum(rgb):
                hits += 1
    return hits / total


class DemoTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.folder = tempfile.mkdtemp(prefix="shotpaint-demo-")
        cls.result = run("demo", "-o", cls.folder)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.folder, ignore_errors=True)

    def path(self, name):
        return os.path.join(self.folder, name)

    def test_the_job_succeeds_and_names_its_steps(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        for step in ("tessellating", "painting the grip", "checking the bodies",
                     "writing STEP, 3MF, STL and OBJ"):
            self.assertIn(step, self.result.stdout)
        for name in ("toothbrush.step", "grip_strokes.jsonl", "materials.json",
                     "toothbrush_painted.3mf", "toothbrush_bodies.step", "toothbrush_bodies.3mf",
                     "toothbrush_painted.obj", "toothbrush_painted.mtl",
                     "report.json", "report.md", "painted.png", "bodies.png"):
            self.assertGreater(os.path.getsize(self.path(name)), 0, name)
        with open(self.path("toothbrush_painted.obj")) as f:
            groups = [l.split()[1] for l in f if l.startswith("usemtl")]
        self.assertEqual(groups, ["m0_PP_substrate", "m1_TPE_grip", "m2_TPE_soft-touch"])
        stls = sorted(os.listdir(self.path("bodies_stl")))
        self.assertEqual(len(stls), 3, stls)
        self.assertFalse([n for n in os.listdir(self.folder) if n.startswith(".shotpaint")])

    def test_the_report_meets_the_molding_checks(self):
        with open(self.path("report.json")) as f:
            report = json.load(f)
        bodies = report["bodies"]
        self.assertEqual([b["material"] for b in bodies],
                         ["PP substrate", "TPE grip", "TPE soft-touch"])
        for b in bodies:
            self.assertTrue(b["valid"], b)
            self.assertTrue(b["closed"], b)
            self.assertGreater(b["volume"], 0.0, b)
        self.assertLessEqual(report["volume_sum_error"], 1e-6)
        self.assertLessEqual(report["overlap_volume"], 1e-6 * report["input_volume"])
        self.assertAlmostEqual(sum(b["volume"] for b in bodies), report["input_volume"],
                               delta=1e-6 * report["input_volume"])
        self.assertEqual(len(report["skin_thickness"]), 2)
        for t in report["skin_thickness"]:
            self.assertGreater(t["samples"], 50, t)
            self.assertAlmostEqual(t["median"], 1.5, delta=0.015)
        steps = [s["step"] for s in report["steps"]]
        self.assertIn("checking the bodies", steps)
        self.assertTrue(all(s["seconds"] >= 0.0 for s in report["steps"]))
        with open(self.path("report.md")) as f:
            md = f.read()
        self.assertIn("![painted part](painted.png)", md)
        for b in bodies:
            self.assertIn("| " + b["name"] + " |", md)

    def test_the_pictures_show_the_part_in_its_materials(self):
        w, h, painted = read_png(self.path("painted.png"))
        self.assertEqual((w, h), (1600, 700))
        self.assertGreater(share_near(painted, GRIP_BLUE), 0.003)  # the thumb pad, seen from above
        self.assertEqual(painted[0][0], (255, 255, 255))  # background
        _, _, bodies = read_png(self.path("bodies.png"))
        self.assertGreater(share_near(bodies, GRIP_BLUE), 0.003)
        self.assertGreater(share_near(bodies, SOFT_ORANGE), 0.001)  # the finger rest, pulled down

    def test_the_painted_part_reads_back_with_its_two_materials(self):
        r = run("info", self.path("toothbrush_painted.3mf"), "--json")
        self.assertEqual(r.returncode, 0, r.stderr)
        info = json.loads(r.stdout)
        self.assertTrue(info["closed"])
        painted = {m["id"]: m for m in info["materials"] if m["triangles"] > 0}
        self.assertEqual(sorted(painted), [0, 1, 2])

    @unittest.skipUnless(prusaslicer.available(), "PrusaSlicer is not installed")
    def test_prusaslicer_reads_the_bodies_as_three_manifold_objects(self):
        info = prusaslicer.run(["--info", self.path("toothbrush_bodies.3mf")]).stdout
        self.assertEqual(info.count("manifold = yes"), 3, info)
        self.assertNotIn("manifold = no", info)
        # The substrate is the whole 190 mm handle; the skins are a pad's size.
        sizes = sorted(float(line.split("=")[1]) for line in info.splitlines()
                       if line.startswith("size_x"))
        self.assertAlmostEqual(sizes[-1], 190.0, delta=0.01)
        self.assertLess(sizes[1], 60.0)

    @unittest.skipUnless(os.access(FREECADCMD, os.X_OK), "FreeCAD is not installed")
    def test_freecad_opens_the_bodies_as_valid_named_solids(self):
        result = self.path("freecad.json")
        env = dict(os.environ, HOME=self.folder, SHOTPAINT_STEP=self.path("toothbrush_bodies.step"),
                   SHOTPAINT_RESULT=result, SHOTPAINT_MERGE="0")
        subprocess.run([FREECADCMD, CHECK_STEP], stdin=subprocess.DEVNULL, capture_output=True,
                       env=env, timeout=600, check=False)
        with open(result) as f:
            report = json.load(f)
        self.assertNotIn("error", report)
        solids = [o for o in report["objects"] if o["ShapeType"] == "Solid"]
        self.assertEqual(sorted(o["Label"] for o in solids),
                         ["TPE grip skin", "TPE soft-touch skin", "substrate"])
        for o in solids:
            self.assertTrue(o["isValid"], o)
            self.assertTrue(o["isClosed"], o)


if __name__ == "__main__":
    unittest.main()
