"""Command-line tests: the real `shotpaint` binary, run the way a user runs it.

SHOTPAINT_BIN names the binary (ctest sets it). Every bad input must give a
non-zero exit, one line on stderr naming what is wrong and where, and no output
file.
"""
import json
import math
import os
import struct
import subprocess
import tempfile
import unittest

BIN = os.environ.get("SHOTPAINT_BIN", "")
MESH_DIR = os.environ.get("SHOTPAINT_MESH_DIR", "")


def run(*args, cwd=None):
    return subprocess.run([BIN, *map(str, args)], capture_output=True, text=True, cwd=cwd,
                          timeout=600)


def box_triangles(lo, hi):
    """12 outward triangles of an axis-aligned box, as lists of 3 points."""
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    p = [(x0 if k & 1 == 0 else x1, y0 if k & 2 == 0 else y1, z0 if k & 4 == 0 else z1)
         for k in range(8)]
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    tris = []
    for a, b, c, d in quads:
        tris += [(p[a], p[b], p[c]), (p[a], p[c], p[d])]
    return tris


def write_binary_stl(path, triangles):
    with open(path, "wb") as f:
        f.write(b"shotpaint test".ljust(80, b" "))
        f.write(struct.pack("<I", len(triangles)))
        for t in triangles:
            f.write(struct.pack("<3f", 0, 0, 0))
            for v in t:
                f.write(struct.pack("<3f", *v))
            f.write(b"\0\0")


def write_strokes(path, samples):
    with open(path, "w") as f:
        for s in samples:
            f.write((s if isinstance(s, str) else json.dumps(s)) + "\n")


@unittest.skipUnless(BIN, "SHOTPAINT_BIN is not set")
class CliTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name
        self.box = os.path.join(self.dir, "box.stl")
        write_binary_stl(self.box, box_triangles((0, 0, 0), (40, 40, 10)))
        self.strokes = os.path.join(self.dir, "s.jsonl")
        write_strokes(self.strokes, [
            {"stroke": 0, "t": 0.0, "p": [10, 10, 10], "r": 3, "m": 1},
            {"stroke": 0, "t": 0.1, "p": [20, 10, 10], "r": 3, "m": 1},
            {"stroke": 1, "t": 0.2, "p": [30, 30, 10], "r": 2, "m": 2},
        ])
        self.out = os.path.join(self.dir, "out.3mf")

    def tearDown(self):
        self.tmp.cleanup()

    def info(self, path):
        r = run("info", path, "--json")
        self.assertEqual(r.returncode, 0, r.stderr)
        return json.loads(r.stdout)

    def expect_failure(self, args, *fragments):
        r = run(*args)
        self.assertNotEqual(r.returncode, 0, r.stdout)
        lines = r.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, r.stderr)
        for fragment in fragments:
            self.assertIn(fragment, lines[0])
        self.assertEqual([f for f in os.listdir(self.dir) if f.startswith("out") or f.startswith(".out")],
                         [], "an output file was left behind")
        return lines[0]

    # --- what works -------------------------------------------------------

    def test_paint_then_info_reports_a_closed_conforming_painted_mesh(self):
        ply = os.path.join(self.dir, "out.ply")
        r = run("paint", self.box, "--strokes", self.strokes, "-o", self.out, "--ply", ply)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("12 original", r.stdout)
        report = self.info(self.out)
        for key in ("triangles", "vertices", "closed", "t_junctions", "boundary_edges",
                    "non_manifold_edges", "materials"):
            self.assertIn(key, report)
        self.assertTrue(report["closed"])
        self.assertEqual(report["t_junctions"], 0)
        self.assertEqual(report["boundary_edges"], 0)
        self.assertGreater(report["triangles"], 12)
        areas = {m["id"]: m["area"] for m in report["materials"]}
        # Capsule of radius 3 and length 10, and a dab of radius 2: painted
        # leaves lie inside, and cover at least the shape shrunk by d' = R/10.
        capsule = math.pi * 9 + 6 * 10
        self.assertLess(areas[1], capsule)
        self.assertGreater(areas[1], math.pi * 2.7 ** 2 + 5.4 * 10)
        self.assertLess(areas[2], math.pi * 4)
        self.assertGreater(areas[2], math.pi * 1.8 ** 2)
        self.assertAlmostEqual(sum(areas.values()), 2 * (1600 + 400 + 400), places=6)
        with open(ply, "rb") as f:
            self.assertTrue(f.read(3) == b"ply")

    def test_paint_writes_an_obj_grouped_by_material(self):
        obj = os.path.join(self.dir, "out.obj")
        r = run("paint", self.box, "--strokes", self.strokes, "-o", self.out, "--obj", obj)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("out.mtl", r.stdout)
        vertices, area, group, library = [], {}, None, None
        with open(obj) as f:
            for line in f:
                words = line.split()
                if not words:
                    continue
                if words[0] == "mtllib":
                    library = words[1]
                elif words[0] == "v":
                    vertices.append([float(x) for x in words[1:4]])
                elif words[0] == "usemtl":
                    group = words[1]
                elif words[0] == "f":
                    a, b, c = (vertices[int(i) - 1] for i in words[1:4])
                    u = [b[k] - a[k] for k in range(3)]
                    v = [c[k] - a[k] for k in range(3)]
                    n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
                    area[group] = area.get(group, 0.0) + 0.5 * math.sqrt(sum(x * x for x in n))
        self.assertEqual(library, "out.mtl")
        # Each group's area is the painted area the 3MF reports for it.
        report = {"m%d_%s" % (m["id"], m["name"].replace(" ", "_")): m["area"]
                  for m in self.info(self.out)["materials"] if m["triangles"]}
        self.assertEqual(set(area), set(report))
        for name, a in report.items():
            self.assertAlmostEqual(area[name], a, delta=1e-6 * a, msg=name)
        with open(os.path.join(self.dir, "out.mtl")) as f:
            self.assertEqual(sorted(l.split()[1] for l in f if l.startswith("newmtl")), sorted(report))

    def test_painting_continues_from_a_saved_3mf(self):
        self.assertEqual(run("paint", self.box, "--strokes", self.strokes, "-o", self.out).returncode, 0)
        first = self.info(self.out)
        more = os.path.join(self.dir, "more.jsonl")
        write_strokes(more, [{"stroke": 0, "t": 0, "p": [30, 10, 10], "r": 2, "m": 3}])
        second_out = os.path.join(self.dir, "out2.3mf")
        r = run("paint", self.out, "--strokes", more, "-o", second_out)
        self.assertEqual(r.returncode, 0, r.stderr)
        second = self.info(second_out)
        a1 = {m["id"]: m["area"] for m in first["materials"]}
        a2 = {m["id"]: m["area"] for m in second["materials"]}
        self.assertAlmostEqual(a1[1], a2[1], places=9)
        self.assertAlmostEqual(a1[2], a2[2], places=9)
        self.assertGreater(a2[3], 0)

    def test_materials_file_names_the_materials(self):
        mats = os.path.join(self.dir, "m.json")
        with open(mats, "w") as f:
            json.dump([{"id": 1, "name": "TPE grip", "color": "#2060c0"}], f)
        r = run("paint", self.box, "--strokes", self.strokes, "-o", self.out, "--materials", mats)
        self.assertEqual(r.returncode, 0, r.stderr)
        names = {m["id"]: (m["name"], m["color"]) for m in self.info(self.out)["materials"]}
        self.assertEqual(names[1], ("TPE grip", "#2060c0"))

    def test_demo_paints_an_s_inside_one_original_triangle(self):
        folder = os.path.join(self.dir, "demo")
        r = run("demo", "--handle", "-o", folder)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("inside 1 original triangle", r.stdout)
        report = self.info(os.path.join(folder, "handle_painted.3mf"))
        self.assertTrue(report["closed"])
        self.assertEqual(report["t_junctions"], 0)
        self.assertLess(report["base_triangles"], 500)
        self.assertGreater(report["triangles"], 10 * report["base_triangles"])
        ids = {m["id"] for m in report["materials"]}
        self.assertTrue({1, 2} <= ids)

    def test_info_on_a_real_mesh(self):
        if not MESH_DIR:
            self.skipTest("SHOTPAINT_MESH_DIR is not set")
        report = self.info(os.path.join(MESH_DIR, "stanford-bunny.obj"))
        self.assertEqual(report["triangles"], 69451)
        self.assertEqual(report["boundary_edges"], 223)
        self.assertFalse(report["closed"])

    # --- bad input ----------------------------------------------------------

    def test_missing_input_file(self):
        self.expect_failure(["paint", os.path.join(self.dir, "nope.stl"), "--strokes", self.strokes,
                             "-o", self.out], "nope.stl")

    def test_truncated_binary_stl(self):
        with open(self.box, "rb") as f:
            data = f.read()
        with open(self.box, "wb") as f:
            f.write(data[:84 + 50 * 5 + 7])
        self.expect_failure(["paint", self.box, "--strokes", self.strokes, "-o", self.out],
                            "box.stl", "byte")

    def test_nan_coordinates(self):
        obj = os.path.join(self.dir, "nan.obj")
        with open(obj, "w") as f:
            f.write("v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n")
        self.expect_failure(["paint", obj, "--strokes", self.strokes, "-o", self.out],
                            "nan.obj", "line 3")

    def test_face_index_out_of_range(self):
        obj = os.path.join(self.dir, "bad.obj")
        with open(obj, "w") as f:
            f.write("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n")
        self.expect_failure(["paint", obj, "--strokes", self.strokes, "-o", self.out],
                            "bad.obj", "line 5")

    def test_empty_mesh(self):
        obj = os.path.join(self.dir, "empty.obj")
        with open(obj, "w") as f:
            f.write("# nothing\n")
        self.expect_failure(["paint", obj, "--strokes", self.strokes, "-o", self.out], "empty.obj")

    def test_bad_radius(self):
        for r, fragment in (("0", "line 1"), ("-2", "line 1"), ("NaN", "line 1"), ("1e308", "line 1")):
            write_strokes(self.strokes, ['{"stroke": 0, "t": 0, "p": [10, 10, 10], "r": %s, "m": 1}' % r])
            self.expect_failure(["paint", self.box, "--strokes", self.strokes, "-o", self.out], fragment)

    def test_unknown_material(self):
        write_strokes(self.strokes, [{"stroke": 0, "t": 0, "p": [10, 10, 10], "r": 2, "m": 16}])
        self.expect_failure(["paint", self.box, "--strokes", self.strokes, "-o", self.out],
                            "s.jsonl", "line 1")

    def test_material_the_3mf_cannot_carry_is_refused_before_painting(self):
        write_strokes(self.strokes, [{"stroke": 0, "t": 0, "p": [10, 10, 10], "r": 2, "m": 15}])
        self.expect_failure(["paint", self.box, "--strokes", self.strokes, "-o", self.out],
                            "s.jsonl", "line 1", "material 15")

    def test_malformed_json_line(self):
        write_strokes(self.strokes, [{"stroke": 0, "t": 0, "p": [10, 10, 10], "r": 2, "m": 1},
                                     '{"stroke": 0, "t": 0.1, "p": [10, 10'])
        self.expect_failure(["paint", self.box, "--strokes", self.strokes, "-o", self.out],
                            "s.jsonl", "line 2")

    def test_missing_strokes_file(self):
        self.expect_failure(["paint", self.box, "--strokes", os.path.join(self.dir, "none.jsonl"),
                             "-o", self.out], "none.jsonl")

    def test_unwritable_output_leaves_nothing(self):
        r = run("paint", self.box, "--strokes", self.strokes, "-o",
                os.path.join(self.dir, "no_such_folder", "out.3mf"))
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("no_such_folder", r.stderr)

    def test_broken_3mf(self):
        bad = os.path.join(self.dir, "broken.3mf")
        with open(bad, "wb") as f:
            f.write(b"PK\x03\x04 this is not a zip")
        self.expect_failure(["info", bad], "broken.3mf")


if __name__ == "__main__":
    unittest.main()
