"""A painted 3MF written by `shotpaint paint` slices in the real PrusaSlicer
with the paint on the second extruder, at the painted place.

Run with Debian's Python from this folder:
    SHOTPAINT_BIN=/path/to/shotpaint /usr/bin/python3 -m unittest -v test_prusaslicer
Tests that need the shotpaint binary skip when SHOTPAINT_BIN is unset; all
skip when /usr/bin/prusa-slicer is missing.
"""

import json
import math
import os
import re
import shlex
import struct
import subprocess
import tempfile
import unittest
import zipfile

import prusaslicer

BOX_SIZE = (40.0, 40.0, 10.0)
DAB = {"stroke": 0, "t": 0, "p": [10, 10, 10], "r": 6, "m": 1}  # on the top face


def write_box_stl(path, size=BOX_SIZE):
    """Binary STL of the box [0, size], outward oriented (12 triangles)."""
    corners = [((k & 1) * size[0], ((k >> 1) & 1) * size[1], ((k >> 2) & 1) * size[2])
               for k in range(8)]
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    triangles = []
    for a, b, c, d in quads:
        triangles += [(a, b, c), (a, c, d)]
    with open(path, "wb") as f:
        f.write(b"shotpaint test box".ljust(80, b" "))
        f.write(struct.pack("<I", len(triangles)))
        for t in triangles:
            p = [corners[i] for i in t]
            u = [p[1][k] - p[0][k] for k in range(3)]
            v = [p[2][k] - p[0][k] for k in range(3)]
            n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
            length = math.sqrt(sum(x * x for x in n))
            f.write(struct.pack("<3f", *(x / length for x in n)))
            for q in p:
                f.write(struct.pack("<3f", *q))
            f.write(struct.pack("<H", 0))


def paint_attributes(path):
    """The slic3rpe:mmu_segmentation value of every <triangle> ('' if absent),
    and whether the model declares MmPaintingVersion."""
    with zipfile.ZipFile(path) as z:
        model = z.read("3D/3dmodel.model").decode("utf-8")
    values = []
    for attrs in re.findall(r"<triangle\b([^>]*)>", model):
        m = re.search(r'slic3rpe:mmu_segmentation="([^"]*)"', attrs)
        values.append(m.group(1) if m else "")
    declared = re.search(r'<metadata name="slic3rpe:MmPaintingVersion">\s*1\s*</metadata>',
                         model) is not None
    return values, declared


def layers_of(moves):
    return sorted({round(m.z, 3) for m in moves})


@unittest.skipUnless(prusaslicer.available(), "prusa-slicer is not installed (/usr/bin/prusa-slicer)")
class PrusaSlicerHelper(unittest.TestCase):
    """The slicing helper itself, on a plain box (no shotpaint needed)."""

    def test_gcode_parser_tracks_tools_and_extrusion(self):
        gcode = "\n".join([
            "M82", "G92 E0", "T0", "G1 X0 Y0 Z0.2 F9000", "G1 X10 Y0 E1.0 ; extrudes",
            "G1 X10 Y10 E0.5", "G92 E0", "T1", "G1 X20 Y10 E0.4", "G1 X30 Y10",
            "M83", ";TYPE:Skirt/Brim", "G1 X30 Y20 E0.3",
            "G1 X30 Y30 E-0.5 ; retract-and-move is not extrusion"])
        moves = prusaslicer.parse_extrusions(gcode)
        self.assertEqual([(m.tool, m.start, m.end) for m in moves],
                         [(0, (0, 0), (10, 0)), (1, (10, 10), (20, 10)), (1, (30, 10), (30, 20))])
        self.assertEqual(moves[2].role, "Skirt/Brim")
        self.assertEqual(prusaslicer.summarize(moves, skip_roles=())[1].moves, 2)
        stats = prusaslicer.summarize(moves)  # the skirt move left out
        self.assertEqual(stats[0].moves, 1)
        self.assertAlmostEqual(stats[0].centroid[0], 5.0)
        self.assertEqual(stats[1].moves, 1)
        self.assertAlmostEqual(stats[1].length, 10.0)
        self.assertAlmostEqual(stats[1].centroid[0], 15.0)

    def test_slices_a_plain_box_headless_on_one_tool(self):
        with tempfile.TemporaryDirectory() as tmp:
            stl = os.path.join(tmp, "box.stl")
            write_box_stl(stl)
            env_display = os.environ.get("DISPLAY")
            moves, stats = prusaslicer.slice_and_summarize(stl, 2)
            self.assertEqual(os.environ.get("DISPLAY"), env_display)
            self.assertEqual(set(stats), {0}, "an unpainted box prints with T0 only")
            first_z = layers_of(moves)[0]
            object_moves = [m for m in moves if m.z == first_z and m.role != "Skirt/Brim"]
            for axis in (0, 1):
                values = [p[axis] for m in object_moves for p in (m.start, m.end)]
                # Perimeter centre lines lie half an extrusion width inside the box.
                self.assertAlmostEqual(max(values) - min(values), BOX_SIZE[axis], delta=1.0)
            first = prusaslicer.summarize(moves, z_max=first_z)[0]
            xs = [p[0] for m in object_moves for p in (m.start, m.end)]
            self.assertAlmostEqual(first.centroid[0], (max(xs) + min(xs)) / 2, delta=0.5)


@unittest.skipUnless(prusaslicer.available(), "prusa-slicer is not installed (/usr/bin/prusa-slicer)")
@unittest.skipUnless(os.environ.get("SHOTPAINT_BIN"),
                     "SHOTPAINT_BIN is not set (path of the shotpaint command line)")
class PaintedBoxInPrusaSlicer(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        folder = cls.tmp.name
        cls.stl = os.path.join(folder, "box.stl")
        cls.strokes = os.path.join(folder, "dab.jsonl")
        cls.painted = os.path.join(folder, "painted.3mf")
        write_box_stl(cls.stl)
        with open(cls.strokes, "w") as f:
            f.write(json.dumps(DAB) + "\n")
        command = shlex.split(os.environ["SHOTPAINT_BIN"]) + [
            "paint", cls.stl, "--strokes", cls.strokes, "-o", cls.painted]
        proc = subprocess.run(command, capture_output=True, text=True, timeout=600)
        if proc.returncode != 0:
            raise AssertionError("%s failed (exit %d):\n%s\n%s" % (
                " ".join(command), proc.returncode, proc.stdout, proc.stderr))

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def check_dab_on_tool1(self, model_path):
        moves, stats = prusaslicer.slice_and_summarize(model_path, 2)
        self.assertIn(0, stats)
        self.assertIn(1, stats, "the painted material should print with T1")
        layers = layers_of(moves)
        top = layers[-1]
        t1_layers = sorted(stats[1].layers)
        # The dab lies on the top face: T1 prints the top layers and nothing low down.
        self.assertAlmostEqual(t1_layers[-1], top, places=3)
        self.assertGreater(t1_layers[0], BOX_SIZE[2] - 3.0, t1_layers)
        # PrusaSlicer places the object on its bed: compare with the box's own
        # centre there, the centroid of the first layer (all T0).
        first = prusaslicer.summarize(moves, z_max=layers[0])
        self.assertEqual(set(first), {0})
        centre = first[0].centroid
        expected = (centre[0] + DAB["p"][0] - BOX_SIZE[0] / 2, centre[1] + DAB["p"][1] - BOX_SIZE[1] / 2)
        top_t1 = prusaslicer.summarize(moves, z_min=top, z_max=top)[1]
        self.assertGreater(top_t1.moves, 10)
        for got in (stats[1].centroid, top_t1.centroid):
            distance = math.hypot(got[0] - expected[0], got[1] - expected[1])
            self.assertLess(distance, 3.0, "T1 centroid %s, expected near %s" % (got, expected))
        # Some of the top layer is still T0: the dab covers only part of it.
        self.assertIn(0, prusaslicer.summarize(moves, z_min=top, z_max=top))
        return stats

    def test_written_3mf_carries_prusaslicer_painting(self):
        values, declared = paint_attributes(self.painted)
        self.assertTrue(declared, "slic3rpe:MmPaintingVersion metadata is missing")
        self.assertGreaterEqual(len(values), 12)
        self.assertTrue(any(values), "no triangle carries slic3rpe:mmu_segmentation")
        for v in values:
            self.assertRegex(v, r"^[0-9A-F]*$")

    def test_paint_slices_on_tool1_at_the_dab(self):
        self.check_dab_on_tool1(self.painted)

    def test_prusaslicer_export_keeps_the_painting(self):
        resaved = os.path.join(self.tmp.name, "resaved.3mf")
        prusaslicer.export_3mf(self.painted, resaved)
        before, _ = paint_attributes(self.painted)
        after, declared = paint_attributes(resaved)
        self.assertTrue(declared)
        self.assertEqual(len(after), len(before))
        self.assertEqual(after, before, "PrusaSlicer re-wrote the painting differently")
        self.check_dab_on_tool1(resaved)


if __name__ == "__main__":
    unittest.main()


@unittest.skipUnless(prusaslicer.available(), "prusa-slicer is not installed (/usr/bin/prusa-slicer)")
@unittest.skipUnless(os.environ.get("SHOTPAINT_BIN"),
                     "SHOTPAINT_BIN is not set (path of the shotpaint command line)")
class DemoInPrusaSlicer(unittest.TestCase):
    """The painting demo's handle slices with the S on extruder 2 and the grip on 3."""

    def test_demo_slices_with_the_s_on_top_and_the_grip_around(self):
        binary = shlex.split(os.environ["SHOTPAINT_BIN"])
        with tempfile.TemporaryDirectory() as folder:
            subprocess.run(binary + ["demo", "--handle", "-o", folder], check=True, capture_output=True,
                           timeout=600)
            model = os.path.join(folder, "handle_painted.3mf")
            info = json.loads(subprocess.run(binary + ["info", model, "--json"], check=True,
                                             capture_output=True, text=True).stdout)
            s_samples = []
            with open(os.path.join(folder, "strokes.jsonl")) as f:
                for line in f:
                    sample = json.loads(line)
                    if sample["m"] == 1:
                        s_samples.append(sample["p"])
            _, stats = prusaslicer.slice_and_summarize(model, 3)
        self.assertEqual(set(stats), {0, 1, 2})
        (lo, hi) = info["bounding_box"]
        centre = [(lo[k] + hi[k]) / 2 for k in range(2)]
        s_centre = [sum(p[k] for p in s_samples) / len(s_samples) for k in range(2)]
        # PrusaSlicer centres the part; the S keeps its offset from the part's centre.
        expected = [stats[0].centroid[k] + s_centre[k] - centre[k] for k in range(2)]
        self.assertLess(math.dist(stats[1].centroid, expected), 3.0)
        height = hi[2] - lo[2]
        self.assertGreater(min(stats[1].layers), 0.8 * height, "the S is only on the top face")
        self.assertLess(min(stats[2].layers), 1.0, "the grip band reaches the first layers")
        self.assertGreater(stats[2].moves, 10 * stats[1].moves)
