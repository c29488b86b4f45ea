"""Command-line tests of `shotpaint split` on a real STEP part.

The part is a box that the real FreeCAD writes as STEP (freecadcmd, headless);
the strokes paint a dab on its top. Every bad input must give a non-zero exit,
one line on stderr naming what is wrong, and no output file.
"""
import json
import os
import subprocess
import tempfile
import unittest
import zipfile

from test_cli import box_triangles, run, write_binary_stl, write_strokes

FREECADCMD = "/usr/bin/freecadcmd"
BOX = (80.0, 40.0, 20.0)  # the box's size; its top face is at z = 20

MAKE_BOX = """
import Part
box = Part.makeBox({0}, {1}, {2})
box.exportStep(r"{3}/box.step")
# Not solids: the box's closed shell alone, and a shell with a face missing.
Part.Shell(box.Faces).exportStep(r"{3}/shell.step")
Part.Shell(box.Faces[:5]).exportStep(r"{3}/open_shell.step")
"""


def make_box_step(folder):
    path = os.path.join(folder, "box.step")
    script = os.path.join(folder, "make_box.py")
    with open(script, "w") as f:
        f.write(MAKE_BOX.format(*BOX, folder))
    env = dict(os.environ, HOME=folder)
    subprocess.run([FREECADCMD, script], stdin=subprocess.DEVNULL, capture_output=True, env=env,
                   timeout=300, check=False)
    return path


def dab_strokes(path, radius=6.0, material=1):
    """One stroke of five samples along x across the top's middle."""
    samples = [{"stroke": 0, "t": 0.1 * k, "p": [34.0 + 3.0 * k, 20.0, BOX[2]], "r": radius,
                "m": material} for k in range(5)]
    write_strokes(path, samples)


@unittest.skipUnless(os.access(FREECADCMD, os.X_OK), "FreeCAD is needed to write the STEP part")
class SplitCliTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.folder = tempfile.mkdtemp(prefix="shotpaint-split-")
        cls.step = make_box_step(cls.folder)
        if not os.path.exists(cls.step):
            raise unittest.SkipTest("FreeCAD did not write the box")
        cls.strokes = os.path.join(cls.folder, "dab.jsonl")
        dab_strokes(cls.strokes)

    def out(self, name):
        return os.path.join(self.folder, name)

    def test_skin_split_writes_every_file_and_a_sound_report(self):
        step, three_mf, stl, report = (self.out("skin.step"), self.out("skin.3mf"),
                                       self.out("skin_stl"), self.out("skin.json"))
        r = run("split", self.step, "--strokes", self.strokes, "--mode", "skin", "--thickness", "2",
                "-o", step, "--3mf", three_mf, "--stl-dir", stl, "--report", report)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(report) as f:
            rep = json.load(f)
        self.assertEqual([b["name"] for b in rep["bodies"]], ["substrate", "Paint 1 skin"])
        for b in rep["bodies"]:
            self.assertTrue(b["valid"] and b["closed"], b)
        box_volume = BOX[0] * BOX[1] * BOX[2]
        self.assertAlmostEqual(rep["input_volume"], box_volume, delta=1e-6 * box_volume)
        self.assertLessEqual(rep["volume_sum_error"], 1e-6)
        self.assertLessEqual(rep["overlap_volume"], 1e-6 * box_volume)
        # On a flat top the skin is the painted area times the thickness.
        skin = rep["bodies"][1]["volume"]
        self.assertGreater(skin, 2.0 * 3.14159 * 5.0 ** 2)
        self.assertLess(skin, 2.0 * (12.0 + 2 * 6.0) * (2 * 6.0))
        self.assertTrue(any(s["step"].startswith("thickening") for s in rep["steps"]))
        [t] = rep["skin_thickness"]
        self.assertGreater(t["samples"], 10)
        for k in ("min", "median", "max"):
            self.assertAlmostEqual(t[k], 2.0, delta=0.02)
        with zipfile.ZipFile(three_mf) as z:
            model = z.read("3D/3dmodel.model").decode()
        self.assertEqual(model.count("<object "), 2)
        self.assertEqual(sorted(os.listdir(stl)), ["0_substrate.stl", "1_Paint_1_skin.stl"])
        with open(step) as f:
            text = f.read()
        self.assertIn("Paint 1 skin", text)
        self.assertIn("substrate", text)

    def test_cut_split_gives_the_column_under_the_dab(self):
        step, report = self.out("cut.step"), self.out("cut.json")
        r = run("split", self.step, "--strokes", self.strokes, "--mode", "cut", "-o", step,
                "--report", report)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(report) as f:
            rep = json.load(f)
        self.assertEqual(len(rep["bodies"]), 2)
        self.assertLessEqual(rep["volume_sum_error"], 1e-6)
        column = rep["bodies"][1]["volume"]
        # A vertical column through the whole height under the painted area.
        self.assertGreater(column, BOX[2] * 3.14159 * 5.0 ** 2)
        self.assertLess(column, BOX[2] * (12.0 + 2 * 6.0) * (2 * 6.0))

    def test_a_band_round_the_box_is_cut_out_by_the_planes_across_its_loops(self):
        # A stroke round the box at x = 40 (top, back, bottom, front): no
        # sweep can cut a band out, so auto spans its two loops, which are
        # planar: the slice between them is a box 40 x 20 and about the
        # band's width (12) long.
        strokes = self.out("band.jsonl")
        x, y, z = BOX
        ring = ([(y * k / 8, z) for k in range(9)] + [(y, z * (8 - k) / 8) for k in range(1, 9)]
                + [(y * (8 - k) / 8, 0.0) for k in range(1, 9)] + [(0.0, z * k / 8) for k in range(1, 9)])
        write_strokes(strokes, [{"stroke": 0, "t": 0.01 * k, "p": [x / 2, py, pz], "r": 6.0,
                                 "m": 1} for k, (py, pz) in enumerate(ring)])
        report = self.out("band.json")
        r = run("split", self.step, "--strokes", strokes, "--mode", "cut", "-o",
                self.out("band.step"), "--report", report)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(report) as f:
            rep = json.load(f)
        names = [b["name"] for b in rep["bodies"]]
        self.assertEqual(names, ["substrate 1", "substrate 2", "Paint 1 (cut)"])
        self.assertLessEqual(rep["volume_sum_error"], 1e-6)
        for b in rep["bodies"]:
            self.assertTrue(b["valid"] and b["closed"], b)
        steps = " ".join(s["step"] for s in rep["steps"])
        self.assertIn("spanning each region's border instead", steps)
        slice_volume = rep["bodies"][2]["volume"]
        self.assertGreater(slice_volume, 0.7 * 12.0 * y * z)
        # (The smoothed border may stand a little outside the painted leaves.)
        self.assertLessEqual(slice_volume, 1.05 * 12.0 * y * z)
        # Asked for, the sweep refuses the band and says what else will do.
        self.expect_refused([self.step, "--strokes", strokes, "--mode", "cut", "--surface",
                             "sweep"], ["wraps round the part", "--surface span"])

    def test_a_closed_mesh_is_split_with_cgal(self):
        mesh, out, report = self.out("box.stl"), self.out("mesh.3mf"), self.out("mesh.json")
        write_binary_stl(mesh, box_triangles((0, 0, 0), BOX))
        r = run("split", mesh, "--strokes", self.strokes, "--thickness", "2", "-o", out,
                "--report", report)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(report) as f:
            rep = json.load(f)
        self.assertEqual(len(rep["bodies"]), 2)
        for b in rep["bodies"]:
            self.assertTrue(b["valid"] and b["closed"], b)
        self.assertLessEqual(rep["volume_sum_error"], 1e-4)
        skin = rep["bodies"][1]["volume"]
        self.assertGreater(skin, 2.0 * 3.14159 * 5.0 ** 2)
        self.assertLess(skin, 2.0 * (12.0 + 2 * 6.0) * (2 * 6.0))
        with zipfile.ZipFile(out) as z:
            self.assertEqual(z.read("3D/3dmodel.model").decode().count("<object "), 2)
        # A mesh's bodies are meshes: STEP is refused before any work.
        r = run("split", mesh, "--strokes", self.strokes, "-o", self.out("mesh.step"))
        self.assertNotEqual(r.returncode, 0)
        self.assertIn(".3mf", r.stderr)
        self.assertFalse(os.path.exists(self.out("mesh.step")))

    def test_a_mesh_end_is_cut_off_along_the_surface_spanning_its_border(self):
        # The box mesh's end (x = 80) under a dab wider than it: the border
        # wraps round the four sides, so auto spans it (and says so).
        mesh, out, report = self.out("end.stl"), self.out("end.3mf"), self.out("end.json")
        write_binary_stl(mesh, box_triangles((0, 0, 0), BOX))
        strokes = self.out("end.jsonl")
        write_strokes(strokes, [{"stroke": 0, "t": 0.0, "p": [80.0, 20.0, 10.0], "r": 30.0,
                                 "m": 1}])
        for surface in ("span", "auto"):
            r = run("split", mesh, "--strokes", strokes, "--mode", "cut", "--surface", surface,
                    "-o", out, "--report", report)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(report) as f:
                rep = json.load(f)
            self.assertEqual([b["name"] for b in rep["bodies"]], ["substrate", "Paint 1 (cut)"])
            for b in rep["bodies"]:
                self.assertTrue(b["valid"] and b["closed"], b)
            self.assertLessEqual(rep["volume_sum_error"], 1e-9)
            end = rep["bodies"][1]["volume"]
            self.assertGreater(end, BOX[1] * BOX[2] * (80 - 62))
            self.assertLess(end, BOX[1] * BOX[2] * (80 - 49))
        self.assertTrue(any("spanning each region's border instead" in s["step"]
                            for s in rep["steps"]), rep["steps"])

    def expect_refused(self, args, words):
        target = self.out("refused.step")
        if "-o" not in args:
            args = [*args, "-o", target]
        r = run("split", *args)
        self.assertNotEqual(r.returncode, 0, r.stdout)
        lines = [l for l in r.stderr.splitlines() if l.strip()]
        self.assertEqual(len(lines), 1, r.stderr)
        for w in words:
            self.assertIn(w, lines[0])
        self.assertFalse(os.path.exists(target))

    def test_bad_input_is_refused_with_one_line_and_no_file(self):
        s = self.strokes
        self.expect_refused([self.step, "--strokes", s, "--thickness", "0"], ["--thickness"])
        self.expect_refused([self.step, "--strokes", s, "--thickness", "-1"], ["--thickness"])
        self.expect_refused([self.step, "--strokes", s, "--thickness", "nan"], ["--thickness"])
        self.expect_refused([self.step, "--strokes", s, "--thickness", "500"], ["does not fit"])
        self.expect_refused([self.step, "--strokes", s, "--mode", "melt"], ["--mode"])
        self.expect_refused([self.step, "--strokes", s, "--mode", "cut", "--surface", "plate"],
                            ["--surface", "auto, sweep, span"])
        # A region lying flat on one face is its own span: nothing is cut.
        self.expect_refused([self.step, "--strokes", s, "--mode", "cut", "--surface", "span"],
                            ["cuts nothing off", "--surface sweep"])
        self.expect_refused([self.step], ["--paint", "--strokes"])
        self.expect_refused([self.step, "--strokes", s, "--direction", "0,0,0"], ["--direction"])
        self.expect_refused([self.out("missing.step"), "--strokes", s], ["missing.step"])
        mesh = self.out("part.stl")
        with open(mesh, "w") as f:
            f.write("solid x\nendsolid x\n")
        self.expect_refused([mesh, "--strokes", s, "-o", self.out("m.3mf")], ["part.stl"])
        closed = self.out("closed.stl")
        write_binary_stl(closed, box_triangles((0, 0, 0), BOX))
        self.expect_refused([closed, "--strokes", s, "--mode", "cut", "--surface", "span", "-o",
                             self.out("m.3mf")], ["cuts nothing off", "--surface sweep"])
        broken = self.out("broken.step")
        with open(broken, "w") as f:
            f.write("ISO-10303-21;\nHEADER;\nnot really\n")
        self.expect_refused([broken, "--strokes", s], ["broken.step"])
        nothing = self.out("nothing.jsonl")
        dab_strokes(nothing, material=0)
        self.expect_refused([self.step, "--strokes", nothing], ["nothing is painted"])

    def test_parts_that_are_not_solids_are_refused(self):
        for name in ("shell.step", "open_shell.step"):
            self.assertTrue(os.path.exists(self.out(name)), name)
            self.expect_refused([self.out(name), "--strokes", self.strokes], [name, "solid"])

    def test_a_region_covering_the_whole_part_is_refused(self):
        # One big dab on each face's middle: the brush paints what faces it.
        everything = self.out("everything.jsonl")
        x, y, z = BOX
        middles = [(x / 2, y / 2, z), (x / 2, y / 2, 0), (0, y / 2, z / 2), (x, y / 2, z / 2),
                   (x / 2, 0, z / 2), (x / 2, y, z / 2)]
        write_strokes(everything, [{"stroke": k, "t": 0.1 * k, "p": list(p), "r": 100.0, "m": 1}
                                   for k, p in enumerate(middles)])
        self.expect_refused([self.step, "--strokes", everything], ["whole part"])
        mesh = self.out("box_everything.stl")
        write_binary_stl(mesh, box_triangles((0, 0, 0), BOX))
        self.expect_refused([mesh, "--strokes", everything, "-o", self.out("refused.3mf")],
                            ["whole"])
        self.assertFalse(os.path.exists(self.out("refused.3mf")))

    def test_a_painting_made_on_another_part_cannot_be_put_on_this_one(self):
        # Painted on a box 100 mm away: its curves lie nowhere on this part.
        other, painted = self.out("other.stl"), self.out("other.3mf")
        write_binary_stl(other, box_triangles((100, 0, 0), (100 + BOX[0], BOX[1], BOX[2])))
        strokes = self.out("other.jsonl")
        write_strokes(strokes, [{"stroke": 0, "t": 0.0, "p": [140.0, 20.0, BOX[2]], "r": 6.0,
                                 "m": 1}])
        r = run("paint", other, "--strokes", strokes, "-o", painted)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.expect_refused([self.step, "--paint", painted], ["other.3mf", "lies elsewhere"])

    def test_a_self_intersecting_mesh_is_refused(self):
        mesh = self.out("two_boxes.stl")
        write_binary_stl(mesh, box_triangles((0, 0, 0), BOX) +
                         box_triangles((10, 10, 10), (30, 30, 30)))
        self.expect_refused([mesh, "--strokes", self.strokes, "-o", self.out("refused.3mf")],
                            ["self-intersect"])
        self.assertFalse(os.path.exists(self.out("refused.3mf")))


if __name__ == "__main__":
    unittest.main()
