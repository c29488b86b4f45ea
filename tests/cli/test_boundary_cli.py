"""Command-line tests of `shotpaint boundary`: paint with `shotpaint paint`, then
trace, filter, smooth and export the boundaries, the way a user runs it.

SHOTPAINT_BIN names the binary (ctest sets it). Every bad input must give a
non-zero exit, one line on stderr naming what is wrong, and no output file.
"""
import json
import math
import os
import re
import tempfile
import unittest
import zipfile

from test_cli import BIN, MESH_DIR, box_triangles, run, write_binary_stl, write_strokes

# The box the dabs land on, its top face at z = 10.
BOX_LO, BOX_HI = (0, 0, 0), (40, 40, 10)
BOX_DIAGONAL = math.dist(BOX_LO, BOX_HI)
DAB_CENTRE, DAB_RADIUS = (20, 20), 4.0
EDGE_LIMIT = 0.1 * DAB_RADIUS  # d' = edge_factor * R with paint's default edge factor

SUMMARY_FILTER = re.compile(r"(\d+) painted triangles reverted, (\d+) unpainted triangles filled")


def polyline_length(points, closed):
    n = len(points)
    segments = n if closed else n - 1
    return sum(math.dist(points[i], points[(i + 1) % n]) for i in range(segments))


def enclosed_area_xy(points):
    """Area of a closed polygon, seen from +z (the shoelace formula)."""
    n = len(points)
    return abs(sum(points[i][0] * points[(i + 1) % n][1] - points[(i + 1) % n][0] * points[i][1]
                   for i in range(n))) / 2


def write_3mf(path, vertices, triangles, paint=None):
    """A minimal 3MF; `paint` gives each triangle's slic3rpe:mmu_segmentation ("" for none)."""
    rows = []
    for i, t in enumerate(triangles):
        extra = f' slic3rpe:mmu_segmentation="{paint[i]}"' if paint and paint[i] else ""
        rows.append(f'<triangle v1="{t[0]}" v2="{t[1]}" v3="{t[2]}"{extra}/>')
    model = (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<model unit="millimeter" xmlns="http://schemas.microsoft.com/3dmanufacturing/core/2015/02"'
        ' xmlns:slic3rpe="http://schemas.slic3r.org/3mf/2017/06">'
        '<resources><object id="1" type="model"><mesh><vertices>'
        + "".join(f'<vertex x="{x}" y="{y}" z="{z}"/>' for x, y, z in vertices)
        + "</vertices><triangles>" + "".join(rows) + "</triangles></mesh></object></resources>"
        '<build><item objectid="1"/></build></model>')
    with zipfile.ZipFile(path, "w") as z:
        z.writestr("[Content_Types].xml",
                   '<?xml version="1.0" encoding="UTF-8"?><Types xmlns="http://schemas.openxmlformats.org/'
                   'package/2006/content-types"><Default Extension="model" ContentType="application/'
                   'vnd.ms-package.3dmanufacturing-3dmodel+xml"/></Types>')
        z.writestr("3D/3dmodel.model", model)


class PaintedBoxTestCase(unittest.TestCase):
    """A scratch folder holding the box as box.stl, and the steps that the
    command tests share: painting it, reading `info`, expecting a failure.
    It has no tests of its own; test_trim_cli builds on it too."""

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name
        self.box = self.path("box.stl")
        write_binary_stl(self.box, box_triangles(BOX_LO, BOX_HI))

    def tearDown(self):
        self.tmp.cleanup()

    def path(self, name):
        return os.path.join(self.dir, name)

    def paint(self, samples, name="painted.3mf"):
        strokes = self.path(name + ".jsonl")
        write_strokes(strokes, samples)
        out = self.path(name)
        r = run("paint", self.box, "--strokes", strokes, "-o", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        return out

    def info(self, path):
        r = run("info", path, "--json")
        self.assertEqual(r.returncode, 0, r.stderr)
        return json.loads(r.stdout)

    def expect_failure(self, args, *fragments):
        """A non-zero exit with one line on stderr holding every fragment, and no new file."""
        before = set(os.listdir(self.dir))
        r = run(*args)
        self.assertNotEqual(r.returncode, 0, r.stdout)
        lines = r.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, r.stderr)
        for fragment in fragments:
            self.assertIn(fragment, lines[0])
        self.assertEqual(sorted(set(os.listdir(self.dir)) - before), [],
                         "an output file was left behind")
        return lines[0]


@unittest.skipUnless(BIN, "SHOTPAINT_BIN is not set")
class BoundaryCliTest(PaintedBoxTestCase):
    def setUp(self):
        super().setUp()
        self.curves = self.path("curves.json")

    def dab(self):
        x, y = DAB_CENTRE
        return self.paint([{"stroke": 0, "t": 0, "p": [x, y, 10], "r": DAB_RADIUS, "m": 1}])

    def boundary(self, painted, *options):
        r = run("boundary", painted, "-o", self.curves, *options)
        self.assertEqual(r.returncode, 0, r.stderr)
        # Progress shows only on a terminal; a successful run says nothing on stderr.
        self.assertEqual(r.stderr, "")
        with open(self.curves) as f:
            return json.load(f)["curves"], r.stdout

    # --- what works -------------------------------------------------------

    def test_a_dab_gives_one_closed_curve_on_the_surface_around_it(self):
        curves, stdout = self.boundary(self.dab())
        self.assertEqual(len(curves), 1)
        c = curves[0]
        self.assertEqual(set(c), {"points", "closed", "materials", "length", "max_surface_distance",
                                  "max_raw_distance"})
        self.assertTrue(c["closed"])
        self.assertEqual(c["materials"], [1, 0])
        self.assertGreater(len(c["points"]), 20)
        self.assertTrue(all(len(p) == 3 for p in c["points"]))
        # The painting lies inside the dab and covers it shrunk by d'; the
        # corner filter takes off at most one more leaf; smoothing strays from
        # the staircase by max_raw_distance, which stays under a leaf's size.
        self.assertLess(c["max_raw_distance"], EDGE_LIMIT)
        radii = [math.dist(p[:2], DAB_CENTRE) for p in c["points"]]
        self.assertLessEqual(max(radii), DAB_RADIUS + c["max_raw_distance"] + 1e-9)
        self.assertGreaterEqual(min(radii), DAB_RADIUS - 2 * EDGE_LIMIT - c["max_raw_distance"])
        # On the top face, within 1e-6 of the part's size (the default tolerance).
        self.assertLessEqual(c["max_surface_distance"], 1e-6 * BOX_DIAGONAL)
        self.assertLessEqual(max(abs(p[2] - 10) for p in c["points"]), 1e-6 * BOX_DIAGONAL)
        self.assertAlmostEqual(c["length"], polyline_length(c["points"], True), delta=1e-9 * c["length"])
        self.assertGreater(c["length"], 2 * math.pi * (DAB_RADIUS - 2 * EDGE_LIMIT))
        self.assertLess(c["length"], 2 * math.pi * DAB_RADIUS * 1.05)
        # The summary names the curve and what was written.
        self.assertIn("1 curve(s), 1 closed, 0 open", stdout)
        self.assertIn(self.curves, stdout)

    def test_painted_side_moves_the_curve(self):
        # The dab painted material 1 (the higher one) over 0: "higher" puts the
        # curve out where the tool's edge ran, "lower" pulls it the other way,
        # and "staircase" follows the traced boundary itself.
        painted = self.dab()
        mean_radius = {}
        raw = {}
        for side in ("higher", "lower", "staircase"):
            curves, _ = self.boundary(painted, "--painted-side", side)
            self.assertEqual(len(curves), 1)
            points = curves[0]["points"]
            mean_radius[side] = sum(math.dist(p[:2], DAB_CENTRE) for p in points) / len(points)
            raw[side] = curves[0]["max_raw_distance"]
        self.assertLess(mean_radius["lower"], mean_radius["staircase"])
        self.assertLess(mean_radius["staircase"], mean_radius["higher"])
        self.assertLess(abs(mean_radius["higher"] - DAB_RADIUS), abs(mean_radius["staircase"] - DAB_RADIUS))
        self.assertLess(raw["staircase"], raw["higher"])

    def test_two_dabs_of_different_materials_give_two_loops(self):
        painted = self.paint([{"stroke": 0, "t": 0, "p": [10, 10, 10], "r": 3, "m": 1},
                              {"stroke": 1, "t": 1, "p": [30, 30, 10], "r": 2, "m": 2}])
        curves, _ = self.boundary(painted)
        self.assertEqual(sorted(c["materials"] for c in curves), [[1, 0], [2, 0]])
        self.assertTrue(all(c["closed"] for c in curves))
        by_material = {c["materials"][0]: c for c in curves}
        self.assertGreater(by_material[1]["length"], by_material[2]["length"])

    def test_overlapping_dabs_meet_in_junctions_and_give_open_curves(self):
        painted = self.paint([{"stroke": 0, "t": 0, "p": [18, 20, 10], "r": 4, "m": 1},
                              {"stroke": 1, "t": 1, "p": [23, 20, 10], "r": 4, "m": 2}])
        curves, stdout = self.boundary(painted)
        pairs = {tuple(c["materials"]) for c in curves}
        self.assertEqual(pairs, {(1, 0), (2, 0), (2, 1)})
        self.assertTrue(all(not c["closed"] for c in curves))
        # Curves meeting at a junction share its point exactly.
        ends = [tuple(p) for c in curves for p in (c["points"][0], c["points"][-1])]
        self.assertTrue(all(ends.count(e) >= 2 for e in ends))
        self.assertIn(f"{len(curves)} curve(s), 0 closed, {len(curves)} open", stdout)

    def test_obj_step_and_iges_files_carry_the_curves(self):
        obj, step, iges = self.path("c.obj"), self.path("c.step"), self.path("c.igs")
        curves, stdout = self.boundary(self.dab(), "--obj", obj, "--step", step, "--iges", iges)
        for f in (obj, step, iges):
            self.assertGreater(os.path.getsize(f), 0)
            self.assertIn(f, stdout)
        with open(obj) as f:
            lines = f.read().splitlines()
        self.assertEqual(sum(line.startswith("v ") for line in lines), len(curves[0]["points"]))
        polylines = [line.split()[1:] for line in lines if line.startswith("l ")]
        self.assertEqual(len(polylines), 1)
        self.assertEqual(polylines[0][0], polylines[0][-1])  # closed: back to the first vertex
        with open(step) as f:
            text = f.read()
        self.assertTrue(text.startswith("ISO-10303-21;"))
        self.assertIn("B_SPLINE_CURVE", text)
        with open(iges) as f:
            first = f.readline()
        self.assertEqual(first[72], "S")  # an IGES start-section record

    def test_spacing_and_spline_kind_change_the_curve(self):
        painted = self.dab()
        fine, _ = self.boundary(painted, "--spacing", "0.5")
        coarse, _ = self.boundary(painted, "--spacing", "2")
        uniform, stdout = self.boundary(painted, "--spacing", "2", "--uniform")
        self.assertIn("uniform", stdout)
        self.assertGreater(len(fine[0]["points"]), len(coarse[0]["points"]))
        self.assertNotEqual(coarse[0]["points"], uniform[0]["points"])
        for c in (fine[0], coarse[0], uniform[0]):
            self.assertTrue(c["closed"])
            self.assertLess(c["max_raw_distance"], EDGE_LIMIT)

    def test_corner_filter_counts_and_filtered_painting(self):
        painted = self.dab()
        filtered = self.path("filtered.3mf")
        _, stdout = self.boundary(painted, "--filtered", filtered)
        m = SUMMARY_FILTER.search(stdout)
        self.assertIsNotNone(m, stdout)
        reverted, filled = int(m.group(1)), int(m.group(2))
        original, after = self.info(painted), self.info(filtered)
        self.assertTrue(after["closed"])
        self.assertEqual(after["t_junctions"], 0)
        self.assertEqual(after["base_triangles"], original["base_triangles"])
        area = lambda report: {x["id"]: x["area"] for x in report["materials"]}
        # Reverting shrinks the painted area, filling grows it; edits only
        # happen when the summary says so.
        if reverted + filled == 0:
            self.assertAlmostEqual(area(after)[1], area(original)[1], places=9)
        else:
            self.assertNotAlmostEqual(area(after)[1], area(original)[1], places=9)
        # Nothing is sharper than 1 degree: the filter must change nothing.
        gentle = self.path("gentle.3mf")
        _, stdout = self.boundary(painted, "--corner-angle", "1", "--filtered", gentle)
        m = SUMMARY_FILTER.search(stdout)
        self.assertEqual((int(m.group(1)), int(m.group(2))), (0, 0))
        self.assertAlmostEqual(area(self.info(gentle))[1], area(original)[1], places=9)
        _, stdout = self.boundary(painted, "--no-corner-filter")
        self.assertIn("corner filter: off", stdout)

    def test_the_bundled_part_has_its_staircase_filtered(self):
        folder = self.path("demo")
        self.assertEqual(run("demo", "--handle", "-o", folder).returncode, 0)
        painted = os.path.join(folder, "handle_painted.3mf")
        curves, stdout = self.boundary(painted)
        m = SUMMARY_FILTER.search(stdout)
        # The "S" is painted with a small brush on a coarse triangle: its
        # staircase has sharp tips for the filter to take off.
        self.assertGreater(int(m.group(1)) + int(m.group(2)), 0)
        self.assertEqual({c["materials"][0] for c in curves}, {1, 2})
        size = math.dist(*self.info(painted)["bounding_box"])
        for c in curves:
            self.assertTrue(c["closed"])
            self.assertLessEqual(c["max_surface_distance"], 1e-6 * size * (1 + 1e-9))
        # A looser tolerance is honoured and needs no more points.
        loose, _ = self.boundary(painted, "--tolerance", str(1e-3 * size))
        self.assertEqual(len(loose), len(curves))
        for a, b in zip(loose, curves):
            self.assertLessEqual(a["max_surface_distance"], 1e-3 * size)
            self.assertLessEqual(len(a["points"]), len(b["points"]))

    def test_repainted_region_is_bounded_by_the_curve(self):
        painted = self.dab()
        repainted = self.path("repainted.3mf")
        curves, stdout = self.boundary(painted, "--repaint", repainted)
        self.assertIn(repainted, stdout)
        report = self.info(repainted)
        self.assertTrue(report["closed"])
        self.assertEqual(report["t_junctions"], 0)
        area = {x["id"]: x["area"] for x in report["materials"]}
        self.assertAlmostEqual(sum(area.values()), 2 * (1600 + 400 + 400), places=6)
        # The painted area is the area the smooth curve encloses on the top face.
        self.assertAlmostEqual(area[1], enclosed_area_xy(curves[0]["points"]),
                               delta=1e-4 * area[1])

    def test_a_dab_on_a_real_mesh(self):
        if not MESH_DIR:
            self.skipTest("SHOTPAINT_MESH_DIR is not set")
        mesh = os.path.join(MESH_DIR, "spot.obj")
        report = self.info(mesh)
        size = math.dist(*report["bounding_box"])
        # A dab centred on the mesh's highest vertex, spanning several triangles.
        with open(mesh) as f:
            vertices = [[float(x) for x in line.split()[1:4]] for line in f if line.startswith("v ")]
        centre = max(vertices, key=lambda v: v[1])
        strokes = self.path("spot.jsonl")
        write_strokes(strokes, [{"stroke": 0, "t": 0, "p": centre, "r": 0.05 * size, "m": 1}])
        painted = self.path("spot.3mf")
        r = run("paint", mesh, "--strokes", strokes, "-o", painted)
        self.assertEqual(r.returncode, 0, r.stderr)
        curves, _ = self.boundary(painted)
        self.assertGreaterEqual(len(curves), 1)
        for c in curves:
            self.assertEqual(c["materials"], [1, 0])
            self.assertGreater(c["length"], 0)
            self.assertLessEqual(c["max_surface_distance"], 1e-6 * size * (1 + 1e-9))
            # The curve is moved half a leaf row off the staircase, towards where
            # the tool's edge ran (leaves there are shorter than d' = R/10), and
            # smoothing adds a little: it must stay within two rows.
            self.assertLess(c["max_raw_distance"], 2 * 0.1 * 0.05 * size)

    # --- bad input ----------------------------------------------------------

    def test_nothing_painted(self):
        painted = self.paint([{"stroke": 0, "t": 0, "p": [20, 20, 10], "r": 4, "m": 0}])
        self.expect_failure(["boundary", painted, "-o", self.curves, "--obj", self.path("c.obj")],
                            "painted.3mf", "nothing is painted", "no boundaries to trace")
        self.expect_failure(["boundary", self.box, "-o", self.curves], "box.stl", "nothing is painted")

    def test_one_material_everywhere(self):
        # The whole box painted with material 1 (PrusaSlicer state 2: "8").
        painted = self.path("painted.3mf")
        corners = sorted({p for t in box_triangles(BOX_LO, BOX_HI) for p in t})
        triangles = [tuple(corners.index(p) for p in t) for t in box_triangles(BOX_LO, BOX_HI)]
        write_3mf(painted, corners, triangles, ["8"] * len(triangles))
        self.assertEqual({m["id"] for m in self.info(painted)["materials"] if m["triangles"]}, {1})
        self.expect_failure(["boundary", painted, "-o", self.curves],
                            "painted.3mf", "material 1 covers the whole part", "no boundaries to trace")

    def test_bad_numbers(self):
        painted = self.dab()
        cases = [("--spacing", "0"), ("--spacing", "-1"), ("--spacing", "nan"), ("--spacing", "inf"),
                 ("--spacing", "abc"), ("--tolerance", "0"), ("--tolerance", "-1e-3"),
                 ("--spacing", ""), ("--tolerance", "NaN"), ("--tolerance", ""), ("--corner-angle", "0"), ("--corner-angle", "-10"),
                 ("--corner-angle", "180.5"), ("--corner-angle", "nan"), ("--corner-angle", ""),
                 ("--crease-angle", "0"), ("--crease-angle", "181"), ("--crease-angle", "nan"),
                 ("--painted-side", "sideways")]
        for option, value in cases:
            with self.subTest(option=option, value=value):
                self.expect_failure(["boundary", painted, "-o", self.curves, "--step",
                                     self.path("c.step"), option, value], option)
        # The edge of the range is allowed.
        self.boundary(painted, "--corner-angle", "180")
        self.boundary(painted, "--crease-angle", "180")

    def test_unreadable_and_broken_files(self):
        self.expect_failure(["boundary", self.path("nope.3mf"), "-o", self.curves], "nope.3mf")
        broken = self.path("broken.3mf")
        with open(broken, "wb") as f:
            f.write(b"PK\x03\x04 this is not a zip")
        self.expect_failure(["boundary", broken, "-o", self.curves], "broken.3mf")
        truncated = self.path("truncated.3mf")
        with open(self.dab(), "rb") as f:
            data = f.read()
        with open(truncated, "wb") as f:
            f.write(data[: len(data) // 2])
        self.expect_failure(["boundary", truncated, "-o", self.curves], "truncated.3mf")
        bad_xml = self.path("bad_xml.3mf")
        with zipfile.ZipFile(bad_xml, "w") as z:
            z.writestr("3D/3dmodel.model", "<model><resources><object")
        self.expect_failure(["boundary", bad_xml, "-o", self.curves], "bad_xml.3mf", "line")
        bad_paint = self.path("bad_paint.3mf")
        write_3mf(bad_paint, [(0, 0, 0), (1, 0, 0), (0, 1, 0)], [(0, 1, 2)], ["Z"])
        self.expect_failure(["boundary", bad_paint, "-o", self.curves], "bad_paint.3mf", "triangle 0")

    def test_non_manifold_edge_between_materials(self):
        # Three triangles on one edge (a "book" of three pages), one painted.
        book = self.path("book.3mf")
        write_3mf(book, [(0, 0, 0), (0, 0, 1), (1, 0, 0), (-1, 0, 0), (0, 1, 0)],
                  [(0, 1, 2), (1, 0, 3), (0, 1, 4)], ["8", "", ""])
        self.expect_failure(["boundary", book, "-o", self.curves], "book.3mf", "shared by 3 triangles")
        # Two triangles running their shared edge the same way.
        flipped = self.path("flipped.3mf")
        write_3mf(flipped, [(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0)], [(0, 1, 2), (1, 2, 3)],
                  ["8", ""])
        self.expect_failure(["boundary", flipped, "-o", self.curves], "flipped.3mf", "orientation")

    def test_unwritable_or_clashing_outputs_write_nothing(self):
        painted = self.dab()
        missing = os.path.join(self.dir, "no_such_folder", "c.step")
        self.expect_failure(["boundary", painted, "-o", self.curves, "--obj", self.path("c.obj"),
                             "--step", missing], "no_such_folder")
        self.expect_failure(["boundary", painted, "-o", self.curves, "--obj", self.curves],
                            "curves.json", "--obj")
        self.expect_failure(["boundary", painted, "-o", self.dir], "is a folder")
        self.expect_failure(["boundary", painted, "-o", self.curves, "--filtered", painted],
                            "would overwrite the input")

    def test_a_failing_later_output_leaves_the_earlier_ones_unwritten(self):
        if not os.path.isdir("/proc"):
            self.skipTest("needs /proc, a folder where no file can be created")
        painted = self.dab()
        with open(self.curves, "w") as f:
            f.write("earlier curves")
        # /proc passes the up-front checks but refuses the file itself, so the
        # STEP file fails after the JSON and OBJ files have been written.
        self.expect_failure(["boundary", painted, "-o", self.curves, "--obj", self.path("c.obj"),
                             "--step", "/proc/shotpaint-test.step"], "/proc/shotpaint-test.step")
        with open(self.curves) as f:
            self.assertEqual(f.read(), "earlier curves")


if __name__ == "__main__":
    unittest.main()
