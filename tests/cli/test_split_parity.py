"""The command line and the Python module split alike: on the same part and
the same painting, `shotpaint split` and shotpaint.CadPart.split (or
shotpaint.split_mesh) give the same bodies, the same report and the same
STEP, because both run the one pipeline (corner filter, smooth boundaries,
split). The part is a box the real FreeCAD writes as STEP, and the same box
as an STL for the mesh route.

Needs SHOTPAINT_BIN (the binary) and the module on PYTHONPATH (ctest sets both).
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest
import zipfile

import shotpaint

from test_cli import BIN, box_triangles, run, write_binary_stl, write_strokes
from test_split_cli import BOX, make_box_step

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import compare_demo  # noqa: E402 (the STEP comparison that leaves out time stamps)

# A stroke of material 1 across the top and a dab of material 2 near it: the
# corner filter has corners to remove on both.
STROKES = [
    [{"stroke": 0, "t": 0.1 * k, "p": [30.0 + 3.0 * k, 20.0, BOX[2]], "r": 5.0, "m": 1}
     for k in range(6)],
    [{"stroke": 1, "t": 0.0, "p": [62.0, 22.0, BOX[2]], "r": 4.0, "m": 2}],
]
MATERIALS = [{"id": 0, "name": "PP", "color": "#eeeeee"},
             {"id": 1, "name": "TPE grip", "color": "#2060c0"},
             {"id": 2, "name": "TPE soft", "color": "#e07828"}]


def paint_in_python(painting):
    for stroke in STROKES:
        painting.paint([s["p"] for s in stroke], radius=stroke[0]["r"], material=stroke[0]["m"])


def bodies_of_report(report):
    return [(b["name"], b["material"], b["volume"], b["valid"], b["closed"]) for b in report["bodies"]]


@unittest.skipUnless(BIN, "SHOTPAINT_BIN is not set")
class SplitParityTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.folder = tempfile.mkdtemp(prefix="shotpaint-parity-")
        cls.step = make_box_step(cls.folder)
        assert os.path.exists(cls.step), "FreeCAD did not write the box"
        cls.strokes = os.path.join(cls.folder, "strokes.jsonl")
        write_strokes(cls.strokes, [s for stroke in STROKES for s in stroke])
        cls.materials = os.path.join(cls.folder, "materials.json")
        with open(cls.materials, "w") as f:
            json.dump(MATERIALS, f)

    def out(self, name):
        return os.path.join(self.folder, name)

    def cli_split(self, part, output, *options):
        report = self.out(os.path.basename(output) + ".json")
        r = run("split", part, "--strokes", self.strokes, "--materials", self.materials,
                "-o", output, "--report", report, *options)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(report) as f:
            return json.load(f)

    def test_a_cad_part_gives_the_same_bodies_and_step_both_ways(self):
        for mode, options in (("skin", ["--thickness", "1.5"]),
                              ("cut", ["--direction", "0,0,1"])):
            with self.subTest(mode=mode):
                cli_step = self.out(f"cli_{mode}.step")
                cli = self.cli_split(self.step, cli_step, "--mode", mode, *options)

                part = shotpaint.CadPart.read(self.step)
                painting = part.tessellate()
                paint_in_python(painting)
                before = painting.to_codes()
                split = part.split(painting, MATERIALS, mode=mode, thickness=1.5,
                                   direction=[0, 0, 1] if mode == "cut" else None)
                self.assertEqual(painting.to_codes(), before)  # the painting is untouched
                py = split.report()
                self.assertEqual(bodies_of_report(py), bodies_of_report(cli))
                self.assertGreaterEqual(len(py["bodies"]), 3)
                self.assertEqual(py["volume_sum_error"], cli["volume_sum_error"])
                self.assertEqual(py["overlap_volume"], cli["overlap_volume"])
                if mode == "skin":
                    self.assertEqual(py["skin_thickness"], cli["skin_thickness"])
                py_step = self.out(f"py_{mode}.step")
                split.write_step(py_step)
                same, how = compare_demo.same_step(cli_step, py_step)
                self.assertTrue(same, how)

    def test_the_filter_the_command_line_applies_is_the_modules_too(self):
        # Without the corner filter the curves, and so the bodies, would differ:
        # the parity above is not a matter of the filter finding nothing.
        part = shotpaint.CadPart.read(self.step)
        painting = part.tessellate()
        paint_in_python(painting)
        filtered = shotpaint.boundaries(painting, corner_angle_deg=135.0)
        plain = shotpaint.boundaries(painting)
        self.assertEqual(len(filtered), len(plain))
        self.assertTrue(any(len(a.points) != len(b.points) or (a.points != b.points).any()
                            for a, b in zip(filtered, plain)))

    def test_a_mesh_gives_the_same_bodies_both_ways(self):
        stl = self.out("box.stl")
        write_binary_stl(stl, box_triangles((0, 0, 0), BOX))
        cli_3mf = self.out("cli_bodies.3mf")
        cli = self.cli_split(stl, cli_3mf, "--thickness", "1.5")

        points, triangles = shotpaint.read_mesh(stl)
        painting = shotpaint.Painting(points, triangles)
        paint_in_python(painting)
        split = shotpaint.split_mesh(painting, MATERIALS, thickness=1.5)
        py = split.report()
        self.assertEqual([b[:2] for b in bodies_of_report(py)], [b[:2] for b in bodies_of_report(cli)])
        for a, b in zip(py["bodies"], cli["bodies"]):
            self.assertAlmostEqual(a["volume"], b["volume"], delta=1e-9 * b["volume"])
        # The bodies point for point (CGAL numbers their vertices its own way).
        py_3mf = self.out("py_bodies.3mf")
        split.write_3mf(py_3mf)
        for path in (cli_3mf, py_3mf):
            with zipfile.ZipFile(path) as z:
                self.assertIn("3D/3dmodel.model", z.namelist())
        ours = sorted(map(tuple, shotpaint.read_mesh(py_3mf)[0].round(9).tolist()))
        theirs = sorted(map(tuple, shotpaint.read_mesh(cli_3mf)[0].round(9).tolist()))
        self.assertEqual(ours, theirs)


if __name__ == "__main__":
    unittest.main()
