"""Command-line tests of `shotpaint trim`: paint a dab with `shotpaint paint`,
then move a stretch of its boundary onto a line, the way a user runs it.

SHOTPAINT_BIN names the binary (ctest sets it). Every bad input must give a
non-zero exit, one line on stderr naming what is wrong, and no output file.
"""
import json
import math
import os
import re
import unittest

from test_boundary_cli import BOX_HI, BOX_LO, PaintedBoxTestCase, enclosed_area_xy, write_3mf
from test_cli import BIN, box_triangles, run

# The dab lands on the box's top face, at z = 10.
TOP = 10
CX, CY = 20.0, 20.0
DAB_RADIUS = 4.0

SUMMARY = re.compile(r"material (\d+) against (\d+): trimmed (\d+) leaves, extended (\d+), "
                     r"stretch ([0-9.e+-]+) replaced, (\d+) leaves added.*?d' ([0-9.e+-]+)")


def segment_area(r, h):
    """Area of the part of a disc of radius r beyond a chord at distance h from its centre."""
    return r * r * math.acos(h / r) - h * math.sqrt(r * r - h * h)


def on_circle(r, angle):
    return [CX + r * math.cos(angle), CY + r * math.sin(angle), TOP]


def area_between_line_and_arc(line, r, start, end, samples=400):
    """Area enclosed by `line` (from the circle at angle `start` to the one at
    `end`) and the arc of radius r back from `end` to `start`, clockwise."""
    arc = [on_circle(r, end + (start - end) * k / samples) for k in range(1, samples)]
    return enclosed_area_xy(line + arc)


@unittest.skipUnless(BIN, "SHOTPAINT_BIN is not set")
class TrimCliTest(PaintedBoxTestCase):
    def setUp(self):
        super().setUp()
        self.out = self.path("out.3mf")

    def dab(self, material=1, name="painted.3mf"):
        return self.paint([{"stroke": 0, "t": 0, "p": [CX, CY, TOP], "r": DAB_RADIUS, "m": material}], name)

    def area(self, painted, material=1):
        areas = {m["id"]: m["area"] for m in self.info(painted)["materials"]}
        return areas.get(material, 0.0)

    def curve(self, painted):
        """The region's single boundary, following the traced staircase."""
        curves_json = self.path("curves.json")
        r = run("boundary", painted, "-o", curves_json, "--no-corner-filter", "--painted-side", "staircase")
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(curves_json) as f:
            curves = json.load(f)["curves"]
        os.remove(curves_json)
        self.assertEqual(len(curves), 1)
        self.assertTrue(curves[0]["closed"])
        return curves[0]

    def line_file(self, content, name="line.json"):
        path = self.path(name)
        with open(path, "w") as f:
            f.write(content if isinstance(content, str) else json.dumps(content))
        return path

    def trim(self, painted, line, *options, out=None):
        out = out or self.out
        r = run("trim", painted, "--line", line, "-o", out, *options)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(r.stderr, "")
        m = SUMMARY.search(r.stdout)
        self.assertIsNotNone(m, r.stdout)
        self.assertIn(out, r.stdout)
        return {"region": int(m.group(1)), "other": int(m.group(2)), "trimmed": int(m.group(3)),
                "extended": int(m.group(4)), "stretch": float(m.group(5)), "added": int(m.group(6)),
                "edge": float(m.group(7)), "stdout": r.stdout}

    def chord(self, r, h=2.0, points=7):
        """from/to where the chord x = CX + h meets the circle of radius r, and the chord."""
        theta = math.acos(h / r)
        start, end = on_circle(r, -theta), on_circle(r, theta)
        line = [[CX + h, start[1] + (end[1] - start[1]) * k / (points - 1), TOP] for k in range(points)]
        return {"from": start, "to": end, "line": line}, theta

    def effective_radius(self, painted, material=1):
        # The painting lies a little inside the dab; its own radius makes the
        # expected areas exact for a round painting.
        return math.sqrt(self.area(painted, material) / math.pi)

    # --- what works -------------------------------------------------------

    def test_a_chord_across_the_dab_trims_the_segment_beyond_it(self):
        painted = self.dab()
        before = self.area(painted)
        r = self.effective_radius(painted)
        h = 2.0
        request, theta = self.chord(r, h)
        result = self.trim(painted, self.line_file(request))
        self.assertEqual((result["region"], result["other"]), (1, 0))
        self.assertGreater(result["trimmed"], 0)
        self.assertEqual(result["extended"], 0)
        self.assertGreater(result["added"], 0)
        # d' by default is the painting's own: paint refined to edges <= 0.1 R.
        d = result["edge"]
        self.assertLessEqual(d, 0.1 * DAB_RADIUS + 1e-9)
        self.assertGreater(d, 0.1 * DAB_RADIUS / 2)
        # The stretch replaced is the staircase along the arc beyond the chord:
        # no shorter than the arc, no longer than its axis-aligned (L1) length.
        arc = 2 * theta * r
        l1 = 2 * r * (1 - math.cos(theta)) + 2 * r * math.sin(theta)
        self.assertGreater(result["stretch"], 0.9 * arc)
        self.assertLess(result["stretch"], l1 + 4 * d)

        # The segment is gone, to within a leaf along the chord.
        chord_length = 2 * math.sqrt(r * r - h * h)
        removed = before - self.area(self.out)
        self.assertAlmostEqual(removed, segment_area(r, h), delta=0.5 * d * chord_length)
        # The boundary now runs along the chord; the far side is untouched.
        c = self.curve(self.out)
        slack = d + c["max_raw_distance"]
        self.assertLessEqual(max(p[0] for p in c["points"]), CX + h + slack)
        near_chord = [p for p in c["points"] if abs(p[1] - CY) < 0.6 * chord_length / 2 and p[0] > CX]
        self.assertGreater(len(near_chord), 5)
        for p in near_chord:
            self.assertAlmostEqual(p[0], CX + h, delta=slack)
        far = [p for p in c["points"] if p[0] < CX - 1]
        self.assertGreater(len(far), 10)
        old_far = [math.dist(p[:2], (CX, CY)) for p in self.curve(painted)["points"] if p[0] < CX - 1]
        for p in far:
            self.assertGreaterEqual(math.dist(p[:2], (CX, CY)), min(old_far) - slack)
            self.assertLessEqual(math.dist(p[:2], (CX, CY)), max(old_far) + slack)
        # The traced curve encloses the painted area (it is flat): the two readings agree.
        self.assertAlmostEqual(enclosed_area_xy(c["points"]), self.area(self.out), delta=0.02 * before)

    def test_a_line_outside_the_dab_extends_it(self):
        painted = self.dab()
        before = self.area(painted)
        r = self.effective_radius(painted)
        start, end = -math.pi / 3, math.pi / 3
        bulge_x = CX + 5.0
        line = [on_circle(r, start), [bulge_x, CY - 2.5, TOP], [bulge_x, CY + 2.5, TOP], on_circle(r, end)]
        result = self.trim(painted, self.line_file({"from": line[0], "to": line[-1], "line": line}))
        self.assertGreater(result["extended"], 0)
        self.assertEqual(result["trimmed"], 0)
        d = result["edge"]
        gained = self.area(self.out) - before
        expected = area_between_line_and_arc(line, r, start, end)
        line_length = sum(math.dist(a, b) for a, b in zip(line, line[1:]))
        self.assertGreater(expected, 5)  # much more than the tolerance below
        self.assertAlmostEqual(gained, expected, delta=0.5 * d * line_length)
        c = self.curve(self.out)
        slack = d + c["max_raw_distance"]
        self.assertAlmostEqual(max(p[0] for p in c["points"]), bulge_x, delta=slack)
        for p in c["points"]:
            if abs(p[1] - CY) < 2 and p[0] > CX:
                self.assertAlmostEqual(p[0], bulge_x, delta=slack)

    def test_a_line_drawn_backwards_gives_the_same_trim(self):
        painted = self.dab()
        request, _ = self.chord(self.effective_radius(painted))
        self.trim(painted, self.line_file(request))
        forwards = self.area(self.out)
        request["line"].reverse()
        backwards_out = self.path("backwards.3mf")
        self.trim(painted, self.line_file(request, "backwards.json"), out=backwards_out)
        self.assertAlmostEqual(self.area(backwards_out), forwards, places=9)

    def test_edge_length_sets_the_resolution_of_the_new_stretch(self):
        painted = self.dab()
        r = self.effective_radius(painted)
        request, _ = self.chord(r)
        line = self.line_file(request)
        default = self.trim(painted, line)
        self.assertIn("the median boundary leaf", default["stdout"])
        fine_out = self.path("fine.3mf")
        fine = self.trim(painted, line, "--edge-length", "0.1", out=fine_out)
        self.assertEqual(fine["edge"], 0.1)
        self.assertNotIn("the median boundary leaf", fine["stdout"])
        self.assertGreater(fine["added"], default["added"])
        # Finer leaves follow the chord more closely.
        removed = self.area(painted) - self.area(fine_out)
        self.assertAlmostEqual(removed, segment_area(r, 2.0), delta=0.5 * 0.1 * 2 * math.sqrt(r * r - 4))

    def test_the_region_comes_from_the_file_or_the_option(self):
        painted = self.dab(material=2)
        request, _ = self.chord(self.effective_radius(painted, 2))
        plain = self.line_file(request)
        self.expect_failure(["trim", painted, "--line", plain, "-o", self.out],
                            "painted.3mf", "material 1 is nowhere on the part", "materials 0, 2")
        by_option = self.trim(painted, plain, "--region", "2")
        self.assertEqual((by_option["region"], by_option["trimmed"] > 0), (2, True))
        in_file = self.line_file(dict(request, region=2), "region2.json")
        os.remove(self.out)
        self.assertEqual(self.trim(painted, in_file)["region"], 2)
        self.assertLess(self.area(self.out, 2), self.area(painted, 2))
        os.remove(self.out)
        self.expect_failure(["trim", painted, "--line", in_file, "-o", self.out, "--region", "1"],
                            "material 1 (--region) is nowhere")

    def test_output_may_replace_the_input(self):
        painted = self.dab()
        before = self.area(painted)
        request, _ = self.chord(self.effective_radius(painted))
        self.trim(painted, self.line_file(request), out=painted)
        self.assertLess(self.area(painted), before)
        self.assertEqual([f for f in os.listdir(self.dir) if f.startswith(".")], [])

    def test_summary_prints_the_areas(self):
        painted = self.dab()
        request, _ = self.chord(self.effective_radius(painted))
        result = self.trim(painted, self.line_file(request), "--summary")
        self.assertIn("painted area per material", result["stdout"])
        self.assertIn(f"{self.area(self.out):.4f}", result["stdout"])

    # --- bad input ----------------------------------------------------------

    def test_bad_line_files(self):
        painted = self.dab()
        good, _ = self.chord(self.effective_radius(painted))
        point = good["line"][1]
        cases = [
            ("missing.json", None, ["missing.json", "cannot open"]),
            ("broken.json", json.dumps(good)[:-5], ["broken.json", "line 1, column", "not valid JSON"]),
            ("list.json", "[1, 2, 3]", ["list.json", "top level", "expected an object"]),
            ("noline.json", {"from": good["from"], "to": good["to"]},
             ["noline.json", "missing field \"line\""]),
            ("nofrom.json", {"to": good["to"], "line": good["line"]}, ["missing field \"from\""]),
            ("text.json", dict(good, line=[point, [point[0], "twenty", TOP]]),
             ["text.json", "\"line\" point 1", "y is a string, not a number"]),
            ("short.json", dict(good, line=[point, point[:2]]), ["\"line\" point 1", "got a list of 2"]),
            ("flat.json", dict(good, line=point), ["\"line\" point 0", "got a number"]),
            ("empty.json", dict(good, line=[]), ["\"line\"", "has no points"]),
            ("notlist.json", dict(good, line="along the edge"), ["\"line\"", "got a string"]),
            ("from.json", dict(good, **{"from": [1, 2]}), ["\"from\"", "expected a point"]),
            ("to.json", dict(good, to=None), ["\"to\"", "got null"]),
            ("huge.json", '{"from": [22, 17, 10], "to": [22, 23, 10],\n "line": [[22, 1e999, 10]]}',
             ["huge.json", "line 2, column", "1e999", "finite"]),
            ("typo.json", dict(good, lines=[]), ["\"lines\"", "unknown field"]),
            ("region.json", dict(good, region=1.5), ["\"region\"", "material id"]),
            ("region99.json", dict(good, region=99), ["\"region\"", "got 99"]),
        ]
        with open(self.out, "w") as f:
            f.write("an earlier trim")
        for name, content, fragments in cases:
            with self.subTest(name):
                line = self.path(name) if content is None else self.line_file(content, name)
                self.expect_failure(["trim", painted, "--line", line, "-o", self.out], *fragments)
                with open(self.out) as f:
                    self.assertEqual(f.read(), "an earlier trim")
        self.expect_failure(["trim", painted, "--line", self.dir, "-o", self.out], "is a folder")

    def test_points_off_the_boundary_or_the_surface(self):
        painted = self.dab()
        good, _ = self.chord(self.effective_radius(painted))
        with open(self.out, "w") as f:
            f.write("an earlier trim")
        cases = [
            ("far.json", dict(good, **{"from": [5, 5, TOP]}), ["far.json", "from (5.0", "from the boundary of material 1"]),
            ("farto.json", dict(good, to=[35, 30, TOP]), ["to (35.0", "from the boundary of material 1"]),
            ("same.json", dict(good, to=good["from"]), ["same boundary point"]),
            ("above.json", dict(good, line=[good["line"][0], [CX + 2, CY, TOP + 5]]),
             ["above.json", "line point 1", "from the surface"]),
        ]
        for name, content, fragments in cases:
            with self.subTest(name):
                self.expect_failure(["trim", painted, "--line", self.line_file(content, name), "-o", self.out],
                                    *fragments)
                with open(self.out) as f:
                    self.assertEqual(f.read(), "an earlier trim")

    def test_bad_options(self):
        painted = self.dab()
        good, _ = self.chord(self.effective_radius(painted))
        line = self.line_file(good)
        for option, value in [("--edge-length", "0"), ("--edge-length", "-0.1"), ("--edge-length", "nan"),
                              ("--edge-length", "inf"), ("--edge-length", "abc"), ("--edge-length", ""),
                              ("--region", "16"), ("--region", "-1"), ("--region", "one")]:
            with self.subTest(option=option, value=value):
                self.expect_failure(["trim", painted, "--line", line, "-o", self.out, option, value], option)
        self.expect_failure(["trim", painted, "--line", line, "-o", self.path("no_such_folder/out.3mf")],
                            "no_such_folder", "does not exist")
        self.expect_failure(["trim", painted, "--line", line, "-o", self.dir], "is a folder")

    def test_nothing_to_trim(self):
        good, _ = self.chord(3.9)
        line = self.line_file(good)
        erased = self.dab(material=0, name="erased.3mf")
        self.expect_failure(["trim", erased, "--line", line, "-o", self.out], "erased.3mf", "nothing is painted")
        self.expect_failure(["trim", self.box, "--line", line, "-o", self.out], "box.stl", "nothing is painted")
        # The whole box painted with material 1 (PrusaSlicer state 2: "8").
        everywhere = self.path("everywhere.3mf")
        corners = sorted({p for t in box_triangles(BOX_LO, BOX_HI) for p in t})
        triangles = [tuple(corners.index(p) for p in t) for t in box_triangles(BOX_LO, BOX_HI)]
        write_3mf(everywhere, corners, triangles, ["8"] * len(triangles))
        self.expect_failure(["trim", everywhere, "--line", line, "-o", self.out],
                            "everywhere.3mf", "material 1 meets no other material")
        self.expect_failure(["trim", self.path("nope.3mf"), "--line", line, "-o", self.out], "nope.3mf")


if __name__ == "__main__":
    unittest.main()
