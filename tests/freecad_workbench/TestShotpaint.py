"""Headless tests of the Shotpaint workbench's document side, in the real
FreeCAD 0.20.2: `freecadcmd -t TestShotpaint` (run_tests.sh sets it up).

Real inputs: the meshes in SHOTPAINT_MESH_DIR (default ../shared/data/meshes beside the repository)
and OCCT's screw.step. Timings go to the console, and as JSON to
SHOTPAINT_FREECAD_TIMINGS when that names a file.
"""

import json
import os
import shutil
import statistics
import subprocess
import tempfile
import time
import unittest

import numpy as np

import FreeCAD as App
import Mesh
import Part

import shotpaint
from shotpaint_freecad import document, palette, results

MESH_DIR = os.environ.get(
    "SHOTPAINT_MESH_DIR", os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../../shared/data/meshes"))
BUNNY = os.path.join(MESH_DIR, "stanford-bunny.obj")
SCREW = "/usr/share/opencascade/data/step/screw.step"
BOX = (80.0, 40.0, 20.0)
DAB = [[34.0 + 3.0 * k, 20.0, BOX[2]] for k in range(5)]


def snapshot(painting):
    """Everything that must survive a save: the leaf arrays and the codes."""
    leaves = painting.leaves()
    return {k: np.array(v, copy=True) for k, v in leaves.items()}, painting.to_codes()


class Case(unittest.TestCase):
    def setUp(self):
        self.folder = tempfile.mkdtemp(prefix="shotpaint_test_")
        self.doc = App.newDocument("ShotpaintTest")

    def tearDown(self):
        for d in list(App.listDocuments().values()):
            App.closeDocument(d.Name)
        shutil.rmtree(self.folder, ignore_errors=True)

    def box_part(self, size=BOX):
        box = self.doc.addObject("Part::Feature", "Box")
        box.Shape = Part.makeBox(*size)
        return document.create_painted_part(self.doc, box)

    def bunny_part(self):
        if not os.path.exists(BUNNY):
            self.skipTest(f"no bunny at {BUNNY}")
        source = self.doc.addObject("Mesh::Feature", "Bunny")
        source.Mesh = Mesh.Mesh(BUNNY)
        return document.create_painted_part(self.doc, source)

    def reopen(self, obj, path=None):
        """Saves, closes and reopens obj's document; returns the reopened obj."""
        doc, name = obj.Document, obj.Name
        path = path or os.path.join(self.folder, "painted.FCStd")
        doc.saveAs(path)
        App.closeDocument(doc.Name)
        self.doc = App.openDocument(path)
        return self.doc.getObject(name)

    def assertSamePainting(self, expected, painting):
        leaves, codes = expected
        now, now_codes = snapshot(painting)
        self.assertEqual(sorted(leaves), sorted(now))
        for k in leaves:
            self.assertEqual(leaves[k].dtype, now[k].dtype, k)
            self.assertTrue(np.array_equal(leaves[k], now[k]), f"{k} differs")
        self.assertEqual(codes, now_codes)


class TestCreate(Case):
    def test_a_box_becomes_a_painted_cad_part(self):
        obj = self.box_part()
        painting = document.painting_of(obj)
        self.assertEqual(obj.SourceKind, "cad")
        self.assertEqual(obj.Source.Name, "Box")
        self.assertGreaterEqual(len(painting.base_triangles), 12)
        diagonal = float(np.linalg.norm(BOX))
        self.assertAlmostEqual(obj.Radius.Value, 0.02 * diagonal, places=6)
        self.assertEqual([m["id"] for m in document.materials_of(obj)], [0, 1, 2, 3, 4])
        self.assertEqual(obj.ActiveMaterial, 1)

    def test_a_real_step_part_is_painted(self):
        if not os.path.exists(SCREW):
            self.skipTest("occt-misc is not installed")
        source = self.doc.addObject("Part::Feature", "Screw")
        source.Shape = Part.read(SCREW)
        obj = document.create_painted_part(self.doc, source)
        self.assertGreater(len(document.painting_of(obj).base_triangles), 1000)
        imported = document.import_painted_part(self.doc, SCREW)
        self.assertEqual(imported.SourceFile, SCREW)
        self.assertEqual(imported.SourceKind, "cad")

    def test_the_bunny_mesh_becomes_a_painted_mesh(self):
        obj = self.bunny_part()
        painting = document.painting_of(obj)
        self.assertEqual(obj.SourceKind, "mesh")
        self.assertEqual(len(painting.base_triangles), obj.Source.Mesh.CountFacets)
        again = document.import_painted_part(self.doc, BUNNY)
        self.assertEqual(len(document.painting_of(again).base_triangles), len(painting.base_triangles))

    def test_what_is_neither_mesh_nor_solid_is_refused_clearly(self):
        face = self.doc.addObject("Part::Feature", "Face")
        face.Shape = Part.makePlane(10, 10)
        with self.assertRaisesRegex(document.PaintedPartError, "no solid.*Face"):
            document.create_painted_part(self.doc, face)
        thing = self.doc.addObject("App::FeaturePython", "Thing")
        with self.assertRaisesRegex(document.PaintedPartError, "neither a mesh nor a solid"):
            document.create_painted_part(self.doc, thing)
        empty = self.doc.addObject("Mesh::Feature", "Empty")
        with self.assertRaisesRegex(document.PaintedPartError, "empty mesh"):
            document.create_painted_part(self.doc, empty)
        with self.assertRaisesRegex(document.PaintedPartError, "imports"):
            document.import_painted_part(self.doc, os.path.join(self.folder, "x.dxf"))
        with self.assertRaisesRegex(document.PaintedPartError, "not a Shotpaint painted part"):
            document.painting_of(thing)
        painted = [o for o in self.doc.Objects if document.is_painted_part(o)]
        self.assertEqual(painted, [])


class TestPaint(Case):
    def test_strokes_paint_and_undo_redo_takes_them_back(self):
        obj = self.box_part()
        kinds = []
        document.add_listener(obj, lambda o, kind: kinds.append(kind))
        painting = document.painting_of(obj)
        blank = snapshot(painting)
        self.assertTrue(document.paint(obj, DAB, 6.0, 1)["contact"])
        self.assertGreater(painting.material_areas()[1], 100.0)
        painted = snapshot(painting)
        document.begin_stroke(obj)
        for x in np.linspace(10.0, 30.0, 20):
            document.add_sample(obj, (x, 10.0, BOX[2]), 3.0, 2)
        self.assertTrue(document.end_stroke(obj))
        self.assertGreater(painting.material_areas()[2], 50.0)
        self.assertTrue(document.undo(obj))
        self.assertSamePainting(painted, painting)
        self.assertTrue(document.undo(obj))
        self.assertSamePainting(blank, painting)
        self.assertFalse(document.undo(obj))
        self.assertTrue(document.redo(obj))
        self.assertSamePainting(painted, painting)
        self.assertEqual(kinds, ["stroke"] + ["sample"] * 20 + ["stroke", "undo", "undo", "redo"])
        self.assertEqual(obj.PaintRevision, 1)  # two steps on, two back, one on again

    def test_freecads_own_undo_reaches_the_painting_in_order(self):
        self.doc.UndoMode = 1  # as in the GUI (freecadcmd documents start without undo)
        obj = self.box_part()
        painting = document.painting_of(obj)
        blank = snapshot(painting)
        document.paint(obj, DAB, 6.0, 1)
        painted = snapshot(painting)
        document.paint(obj, [[10.0, 10.0, BOX[2]], [20.0, 10.0, BOX[2]]], 3.0, 2)
        both = snapshot(painting)
        step = f"Shotpaint: stroke ({obj.Label})"
        self.assertEqual(self.doc.UndoNames[:2], [step, step])
        # Another change on top: the part's own undo refuses to jump it, FreeCAD's takes it first.
        box = self.doc.getObject("Box")
        self.doc.openTransaction("Move the box")
        box.Placement.Base = App.Vector(0, 0, 5)
        self.doc.commitTransaction()
        with self.assertRaisesRegex(document.PaintedPartError, "Move the box"):
            document.undo(obj)
        self.assertFalse(document.can_step(obj, "undo"))
        self.doc.undo()
        self.assertEqual(box.Placement.Base.z, 0.0)
        self.assertSamePainting(both, painting)
        self.assertTrue(document.can_step(obj, "undo"))
        self.doc.undo()
        self.assertSamePainting(painted, painting)
        self.assertTrue(document.undo(obj))  # the part's own undo: FreeCAD's next step
        self.assertSamePainting(blank, painting)
        self.assertEqual(self.doc.RedoNames[:2], [step, step])
        self.doc.redo()
        self.assertSamePainting(painted, painting)
        # The corner filter is a step too, named for what it did (here it
        # fills the notch a thin stroke across the dab's edge leaves).
        document.paint(obj, [[46.0, 26.5, BOX[2]], [46.0, 24.0, BOX[2]]], 0.6, 0)
        notched = snapshot(painting)
        self.assertTrue(document.filter_corners(obj, 135.0)["changed"])
        self.assertEqual(self.doc.UndoNames[0], f"Shotpaint: corner filter ({obj.Label})")
        self.assertEqual(self.doc.RedoNames, [])
        self.doc.undo()
        self.assertSamePainting(notched, painting)
        # A filter that changes nothing is no step (an undo would take the stroke back).
        names = self.doc.UndoNames
        self.doc.undo()
        self.assertSamePainting(painted, painting)
        self.assertFalse(document.filter_corners(obj, 1.0)["changed"])
        self.assertEqual(len(self.doc.UndoNames), len(names) - 1)
        # What the document saves is the painting as it is after the undos.
        reopened = self.reopen(obj)
        self.assertSamePainting(painted, document.painting_of(reopened))

    def test_undo_past_the_documents_history_stays_in_step(self):
        # FreeCAD keeps a limited history: here it loses the first three strokes.
        self.doc.UndoMode = 1
        obj = self.box_part()
        painting = document.painting_of(obj)
        states = [snapshot(painting)]
        for k in range(5):
            document.paint(obj, [[10.0 + 12.0 * k, 20.0, BOX[2]]], 3.0, 1 + k % 3)
            states.append(snapshot(painting))
            if k == 2:
                self.doc.clearUndos()
        self.assertEqual(len(self.doc.UndoNames), 2)
        for expected in (4, 3, 2, 1):  # two through FreeCAD, two from the kernel alone
            self.assertTrue(document.undo(obj))
            self.assertSamePainting(states[expected], painting)
        # FreeCAD's redo finds the revision it recorded: the kernel catches up to it.
        self.assertEqual(len(self.doc.RedoNames), 2)
        self.assertTrue(document.redo(obj))
        self.assertSamePainting(states[4], painting)
        self.doc.redo()
        self.assertSamePainting(states[5], painting)

    def test_an_undo_mid_stroke_or_after_a_rename_stays_in_step(self):
        self.doc.UndoMode = 1
        obj = self.box_part()
        painting = document.painting_of(obj)
        blank = snapshot(painting)
        document.paint(obj, DAB, 6.0, 1)
        painted = snapshot(painting)
        obj.Label = "Lid"  # the step keeps the name it was made with
        self.assertTrue(document.can_step(obj, "undo"))
        self.assertTrue(document.undo(obj))
        self.assertSamePainting(blank, painting)
        self.assertTrue(document.redo(obj))
        self.assertSamePainting(painted, painting)
        # Edit > Undo with a stroke under way: the unfinished stroke goes, then the step.
        document.begin_stroke(obj)
        for x in np.linspace(10.0, 30.0, 10):
            document.add_sample(obj, (x, 10.0, BOX[2]), 3.0, 2)
        self.doc.undo()
        self.assertFalse(painting.kernel.stroke_open)
        self.assertSamePainting(blank, painting)
        self.doc.redo()
        self.assertSamePainting(painted, painting)  # without the unfinished stroke

    def test_the_palette_adds_renames_and_recolors(self):
        obj = self.box_part()
        added = palette.add_material(obj, name="TPE grip", color="#2060C0")
        self.assertEqual(added, {"id": 5, "name": "TPE grip", "color": "#2060c0"})
        document.set_material(obj, 1, name="Hard shell")
        document.set_material(obj, 9, color="#00ff00")
        ids = [m["id"] for m in document.materials_of(obj)]
        self.assertEqual(ids, [0, 1, 2, 3, 4, 5, 9])
        self.assertEqual(palette.material(obj, 1)["name"], "Hard shell")
        palette.set_active_material(obj, 9)
        self.assertEqual(obj.ActiveMaterial, 9)
        for bad in (dict(id=15), dict(id=1, color="blue"), dict(id=1, name=" ")):
            with self.assertRaises(palette.PaletteError):
                document.set_material(obj, **bad)
        while len(document.materials_of(obj)) < palette.MATERIAL_COUNT:
            palette.add_material(obj)
        with self.assertRaisesRegex(palette.PaletteError, "all 14 paints"):
            palette.add_material(obj)


class TestSaveAndReopen(Case):
    def test_a_painted_box_survives_bit_for_bit(self):
        obj = self.box_part()
        document.paint(obj, DAB, 6.0, 1)
        document.set_material(obj, 1, name="TPE grip", color="#2060c0")
        saved = snapshot(document.painting_of(obj))
        obj = self.reopen(obj)
        self.assertSamePainting(saved, document.painting_of(obj))
        self.assertEqual(palette.material(obj, 1)["name"], "TPE grip")
        # A stroke after reopening, saved under the same name (save, not saveAs).
        document.paint(obj, [[10.0, 10.0, BOX[2]]], 4.0, 2)
        saved = snapshot(document.painting_of(obj))
        path, name = self.doc.FileName, obj.Name
        self.doc.save()
        App.closeDocument(self.doc.Name)
        self.doc = App.openDocument(path)
        self.assertSamePainting(saved, document.painting_of(self.doc.getObject(name)))

    def test_a_painted_bunny_survives_bit_for_bit(self):
        obj = self.bunny_part()
        painting = document.painting_of(obj)
        points = painting.base_points
        top = points[np.argsort(points[:, 1])[-400:]]
        stroke = top[np.argsort(top[:, 0])][::20]
        document.paint(obj, stroke, obj.Radius.Value, 3)
        self.assertGreater(painting.material_areas()[3], 0.0)
        saved = snapshot(painting)
        obj = self.reopen(obj)
        self.assertSamePainting(saved, document.painting_of(obj))
        self.assertEqual(document.painting_of(obj).undo_count, 0)

    def test_a_damaged_paint_file_leaves_the_document_open_with_a_clear_error(self):
        obj = self.box_part()
        document.paint(obj, DAB, 6.0, 1)
        document.flush(obj)
        with open(obj.PaintData, "wb") as f:
            f.write(b"not an npz")
        obj = self.reopen(obj)
        with self.assertRaisesRegex(document.PaintedPartError, "could not be restored"):
            document.painting_of(obj)


class TestResults(Case):
    def painted_box(self):
        obj = self.box_part()
        document.paint(obj, DAB, 6.0, 1)
        document.set_material(obj, 1, name="TPE grip", color="#2060c0")
        return obj

    def test_boundaries_become_wires_lying_on_the_part(self):
        obj = self.painted_box()
        wires = results.boundary_wires(obj)
        self.assertEqual(len(wires), len(shotpaint.boundaries(document.painting_of(obj))))
        self.assertGreaterEqual(len(wires), 1)
        box = Part.makeBox(*BOX)
        for wire in wires:
            self.assertTrue(wire.Shape.isValid())
            self.assertIn(wire, obj.BoundaryGroup.Group)
            self.assertGreater(wire.Shape.Length, 2 * 6.0)
            for p in wire.Shape.discretize(50):
                self.assertLess(box.distToShape(Part.Vertex(p))[0], 1e-3)
        again = results.boundary_wires(obj, kind="polyline")
        self.assertEqual(len(obj.BoundaryGroup.Group), len(again))

    def test_a_trim_notches_the_region_undoes_and_survives_reopening(self):
        obj = self.painted_box()
        painting = document.painting_of(obj)
        before = painting.material_areas()[1]
        # The dab's straight edge runs along y = 26 for x in 34..46: a notch 6 wide, 3 deep.
        line = [[37.0, 26.0, 20.0], [37.0, 23.0, 20.0], [43.0, 23.0, 20.0], [43.0, 26.0, 20.0]]
        dense = np.vstack([np.linspace(line[k], line[k + 1], 12, endpoint=False)
                           for k in range(3)] + [np.array(line[-1:])])
        revision = obj.PaintRevision
        result = document.trim(obj, line[0], line[-1], dense, 1)
        self.assertTrue(result["changed"])
        self.assertGreater(result["trimmed"], 0)
        self.assertEqual(result["extended"], 0)
        self.assertGreater(obj.PaintRevision, revision)
        after = painting.material_areas()[1]
        self.assertAlmostEqual(before - after, 18.0, delta=0.5 * 0.6 * 12.0)
        trimmed = snapshot(painting)
        self.assertTrue(document.undo(obj))
        self.assertAlmostEqual(painting.material_areas()[1], before, places=9)
        self.assertTrue(document.redo(obj))
        reopened = self.reopen(obj)
        self.assertSamePainting(trimmed, document.painting_of(reopened))
        with self.assertRaises(shotpaint.InvalidInputError):
            document.trim(reopened, [5.0, 5.0, 20.0], [10.0, 5.0, 20.0],
                          [[5.0, 5.0, 20.0], [10.0, 5.0, 20.0]], 1)  # far from the region
        self.assertSamePainting(trimmed, document.painting_of(reopened))

    def test_repainting_gives_a_mesh_per_material_bounded_by_the_curves(self):
        obj = self.painted_box()
        obj.removeProperty("RepaintGroup")  # as in a document saved before it existed
        codes = document.painting_of(obj).to_codes()
        meshes = results.repainted_meshes(obj)
        self.assertEqual(sorted(m.ShotpaintMaterial for m in meshes), [0, 1])
        self.assertEqual(set(obj.RepaintGroup.Group), set(meshes))
        by_id = {m.ShotpaintMaterial: m for m in meshes}
        self.assertIn("TPE grip", by_id[1].Label)
        self.assertEqual(by_id[1].ShotpaintColor, "#2060c0")
        total = 2 * (BOX[0] * BOX[1] + BOX[0] * BOX[2] + BOX[1] * BOX[2])
        # FreeCAD keeps mesh points in single precision.
        self.assertAlmostEqual(sum(m.Mesh.Area for m in meshes) / total, 1.0, places=5)
        # The dab: a 12 x 12 square and two half discs of radius 6, on the top face.
        dab = 12.0 * 12.0 + np.pi * 36.0
        self.assertAlmostEqual(by_id[1].Mesh.Area / dab, 1.0, delta=0.015)
        points = np.array([(p.x, p.y, p.z) for p in by_id[1].Mesh.Points])
        self.assertTrue(np.allclose(points[:, 2], BOX[2], atol=1e-5))
        self.assertEqual(document.painting_of(obj).to_codes(), codes)
        again = results.repainted_meshes(obj)
        self.assertEqual(len(obj.RepaintGroup.Group), len(again))

    def test_a_skin_split_gives_valid_solids_and_exports(self):
        obj = self.painted_box()
        bodies = results.split(obj, mode="skin", thickness=2.0)
        self.assertEqual(len(bodies), 2)
        volumes = []
        for body in bodies:
            self.assertTrue(body.Shape.isValid())
            self.assertEqual(len(body.Shape.Solids), 1)
            volumes.append(body.Shape.Volume)
        self.assertAlmostEqual(sum(volumes) / (80 * 40 * 20), 1.0, places=4)
        self.assertEqual(bodies[1].ShotpaintColor, "#2060c0")
        self.assertIn("TPE grip", bodies[1].Label)
        report = json.loads(obj.SplitReport)
        self.assertLess(report["volume_sum_error"], 1e-9)
        # FreeCAD's own Shape.Volume agrees with the report, body by body.
        for volume, measured in zip(volumes, report["bodies"]):
            self.assertAlmostEqual(volume, measured["volume"], delta=1e-6 * measured["volume"])
        step = os.path.join(self.folder, "bodies.step")
        self.assertEqual(results.export_bodies(obj, step), [step])
        import Import
        # Headless 0.20.2 crashes in Import.insert when it makes an App::LinkGroup.
        App.ParamGet("User parameter:BaseApp/Preferences/Mod/Import").SetBool("UseLinkGroup", False)
        check = App.newDocument("StepCheck")
        Import.insert(step, check.Name)
        solids = sum(len(o.Shape.Solids) for o in check.Objects if hasattr(o, "Shape")
                     and o.TypeId == "Part::Feature")
        self.assertEqual(solids, 2)
        three_mf = os.path.join(self.folder, "bodies.3mf")
        results.export_bodies(obj, three_mf)
        points, triangles = shotpaint.read_mesh(three_mf)
        self.assertGreater(len(triangles), 24)
        self.assertTrue(np.allclose(points.min(0), 0.0, atol=1e-6))
        self.assertTrue(np.allclose(points.max(0), BOX, atol=1e-6))
        stl = results.export_bodies(obj, os.path.join(self.folder, "bodies.stl"))
        self.assertEqual(len(stl), 2)
        self.assertTrue(all(os.path.getsize(p) > 84 for p in stl))
        # IGES, read back by FreeCAD's own importer: the same two solids, same volumes.
        iges = os.path.join(self.folder, "bodies.igs")
        self.assertEqual(results.export_bodies(obj, iges), [iges])
        read = Part.read(iges)
        self.assertEqual(len(read.Solids), 2)
        self.assertEqual(sorted(round(s.Volume, 1) for s in read.Solids), sorted(round(v, 1) for v in volumes))

    def test_a_cut_split_after_reopening(self):
        obj = self.painted_box()
        obj = self.reopen(obj)
        bodies = results.split(obj, mode="cut", direction=(0, 0, 1))
        self.assertGreaterEqual(len(bodies), 2)
        self.assertTrue(all(b.Shape.isValid() and len(b.Shape.Solids) == 1 for b in bodies))
        # The bodies' faces are cut where FreeCAD's quick rule needs it, so its
        # Shape.Volume agrees with the report body by body (docs/molding_split.md).
        report = json.loads(obj.SplitReport)
        self.assertLess(report["volume_sum_error"], 1e-6)
        for body, measured in zip(bodies, report["bodies"]):
            self.assertAlmostEqual(body.Shape.Volume, measured["volume"],
                                   delta=1e-6 * measured["volume"])
        total = sum(b.Shape.Volume for b in bodies)
        self.assertAlmostEqual(total / (80 * 40 * 20), 1.0, delta=1e-6)
        self.assertEqual(obj.SplitMode, "cut")
        again = results.split(obj)  # the stored settings, replacing the bodies
        self.assertEqual(len(obj.BodyGroup.Group), len(again))

    def test_a_painted_end_is_cut_off_across_its_border_and_the_choice_is_kept(self):
        cylinder = self.doc.addObject("Part::Feature", "Post")
        cylinder.Shape = Part.makeCylinder(10, 60)
        obj = document.create_painted_part(self.doc, cylinder)
        self.assertEqual(obj.CutSurface, "auto")
        document.paint(obj, [(0.0, 0.0, 60.0)], 14.0, 1)
        bodies = results.split(obj, mode="cut", surface="span")
        self.assertEqual(len(bodies), 2)
        self.assertTrue(all(b.Shape.isValid() and len(b.Shape.Solids) == 1 for b in bodies))
        cap = bodies[1].Shape
        self.assertAlmostEqual(cap.BoundBox.ZMax, 60.0, places=6)
        self.assertGreater(cap.BoundBox.ZMin, 48.0)  # cut across the side, below the end
        self.assertEqual(obj.CutSurface, "span")
        obj = self.reopen(obj)
        self.assertEqual(obj.CutSurface, "span")
        again = results.split(obj)  # the stored settings
        self.assertEqual(len(again), 2)
        self.assertAlmostEqual(again[1].Shape.Volume, cap.Volume, delta=1e-6 * cap.Volume)

    def test_a_part_saved_before_the_cut_surface_existed_still_splits(self):
        obj = self.painted_box()
        obj.removeProperty("CutSurface")
        obj = self.reopen(obj)
        self.assertNotIn("CutSurface", obj.PropertiesList)
        bodies = results.split(obj, mode="cut", direction=(0, 0, 1))
        self.assertEqual(len(bodies), 2)
        self.assertEqual(obj.CutSurface, "auto")

    def test_a_closed_mesh_splits_into_mesh_bodies(self):
        source = self.doc.addObject("Mesh::Feature", "MeshBox")
        source.Mesh = Mesh.createBox(*BOX)
        source.Mesh = source.Mesh.copy()
        source.Placement.Base = App.Vector(*(s / 2 for s in BOX))
        obj = document.create_painted_part(self.doc, source)
        document.paint(obj, DAB, 6.0, 1)
        bodies = results.split(obj, thickness=2.0)
        self.assertEqual([b.TypeId for b in bodies], ["Mesh::Feature"] * 2)
        self.assertTrue(all(b.Mesh.isSolid() for b in bodies))
        self.assertAlmostEqual(sum(b.Mesh.Volume for b in bodies) / (80 * 40 * 20), 1.0, places=3)
        with self.assertRaisesRegex(results.ResultError, "mesh"):
            results.export_bodies(obj, os.path.join(self.folder, "x.step"))
        path = os.path.join(self.folder, "mesh_bodies.3mf")
        results.export_bodies(obj, path)
        _, triangles = shotpaint.read_mesh(path)
        self.assertEqual(len(triangles), sum(b.Mesh.CountFacets for b in bodies))


def painted_3mf(path, painting):
    """A one-object 3MF with PrusaSlicer's paint attribute, written by hand."""
    import zipfile
    points, triangles = painting.base_points, painting.base_triangles
    codes = painting.to_codes()
    vertices = "".join(f'<vertex x="{x!r}" y="{y!r}" z="{z!r}"/>' for x, y, z in points.tolist())
    tris = "".join(f'<triangle v1="{a}" v2="{b}" v3="{c}"' +
                   (f' slic3rpe:mmu_segmentation="{code}"' if code else "") + "/>"
                   for (a, b, c), code in zip(triangles.tolist(), codes))
    model = ('<?xml version="1.0" encoding="UTF-8"?><model unit="millimeter" '
             'xmlns="http://schemas.microsoft.com/3dmanufacturing/core/2015/02" '
             'xmlns:slic3rpe="http://schemas.slic3r.org/3mf/2017/06"><resources>'
             '<basematerials id="1"><base name="Shell" displaycolor="#808080FF"/>'
             '<base name="Grip" displaycolor="#2060C0FF"/></basematerials>'
             f'<object id="2" type="model"><mesh><vertices>{vertices}</vertices>'
             f'<triangles>{tris}</triangles></mesh></object></resources>'
             '<build><item objectid="2"/></build></model>')
    rels = ('<?xml version="1.0" encoding="UTF-8"?><Relationships xmlns="http://schemas.'
            'openxmlformats.org/package/2006/relationships"><Relationship Target="/3D/3dmodel.model"'
            ' Id="rel0" Type="http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"/>'
            '</Relationships>')
    with zipfile.ZipFile(path, "w") as z:
        z.writestr("[Content_Types].xml", '<?xml version="1.0" encoding="UTF-8"?><Types xmlns='
                   '"http://schemas.openxmlformats.org/package/2006/content-types"><Default '
                   'Extension="model" ContentType="application/vnd.ms-package.3dmanufacturing'
                   '-3dmodel+xml"/></Types>')
        z.writestr("_rels/.rels", rels)
        z.writestr("3D/3dmodel.model", model)


class TestPainted3mf(Case):
    def test_a_painted_3mf_imports_with_its_paint_and_names(self):
        obj = self.box_part()
        document.paint(obj, DAB, 6.0, 1)
        path = os.path.join(self.folder, "painted.3mf")
        painted_3mf(path, document.painting_of(obj))
        imported = document.import_painted_part(self.doc, path)
        self.assertEqual(document.painting_of(imported).to_codes(),
                         document.painting_of(obj).to_codes())
        self.assertEqual(palette.material(imported, 1)["name"], "Grip")
        self.assertEqual(palette.material(imported, 1)["color"], "#2060c0")


CHILD_SCRIPT = """
import json, os, FreeCAD
doc = FreeCAD.openDocument(os.environ["SHOTPAINT_DOC"])
o = doc.getObject("PaintedPart")
json.dump({"objects": [x.Name for x in doc.Objects], "proxy": repr(getattr(o, "Proxy", None)),
           "label2": o.Label2, "paint_file": os.path.isfile(o.PaintData)},
          open(os.environ["SHOTPAINT_RESULT"], "w"))
"""


class TestWithoutTheModule(Case):
    def run_fresh_freecad(self, doc_path, mod_folder_maker):
        home = tempfile.mkdtemp(prefix="home_", dir=self.folder)
        mod = os.path.join(home, ".local", "share", "FreeCAD", "Mod")
        os.makedirs(mod)
        mod_folder_maker(mod)
        script = os.path.join(self.folder, "child.py")
        with open(script, "w") as f:
            f.write(CHILD_SCRIPT)
        env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
        result = os.path.join(home, "child.json")
        env.update(HOME=home, SHOTPAINT_DOC=doc_path, SHOTPAINT_RESULT=result)
        # -c, not a script argument: freecadcmd runs a script file twice when it opens a document.
        run = subprocess.run([shutil.which("freecadcmd") or "freecadcmd", "-c",
                              f"exec(open({script!r}).read())"], env=env, stdin=subprocess.DEVNULL,
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=300, text=True)
        self.assertTrue(os.path.exists(result), run.stdout[-3000:])
        with open(result) as f:
            return json.load(f), run.stdout

    def test_a_document_opens_without_the_workbench_and_says_why(self):
        obj = self.box_part()
        document.paint(obj, DAB, 6.0, 1)
        path = os.path.join(self.folder, "painted.FCStd")
        self.doc.saveAs(path)
        installed = os.path.dirname(os.path.dirname(document.__file__))

        def without_package(mod):  # the add-on, less shotpaint_freecad
            shutil.copytree(installed, os.path.join(mod, "Shotpaint"),
                            ignore=shutil.ignore_patterns("shotpaint_freecad", "Test*"))

        state, output = self.run_fresh_freecad(path, without_package)
        self.assertIn("PaintedPart", state["objects"])
        self.assertIn("Box", state["objects"])
        self.assertTrue(state["paint_file"])
        self.assertIn("Shotpaint workbench installed", state["label2"])
        self.assertIn("the workbench package 'shotpaint_freecad' is not installed", output)
        # No Shotpaint at all: FreeCAD itself names the missing module.
        state, output = self.run_fresh_freecad(path, lambda mod: None)
        self.assertIn("PaintedPart", state["objects"])
        self.assertEqual(state["proxy"], "None")
        self.assertIn("shotpaint_freecad.document", output)


class TestTimings(Case):
    def test_measure_the_bunny(self):
        if not os.path.exists(BUNNY):
            self.skipTest(f"no bunny at {BUNNY}")
        create, stroke, save, reopen = [], [], [], []
        for run in range(3):
            source = self.doc.addObject("Mesh::Feature", "Bunny")
            source.Mesh = Mesh.Mesh(BUNNY)
            t = time.perf_counter()
            obj = document.create_painted_part(self.doc, source)
            create.append(time.perf_counter() - t)
            points = document.painting_of(obj).base_points
            top = points[np.argsort(points[:, 1])[-400:]]
            samples = top[np.argsort(top[:, 0])][::20][:20]
            t = time.perf_counter()
            document.begin_stroke(obj)
            for p in samples:
                document.add_sample(obj, p, obj.Radius.Value, 1)
            document.end_stroke(obj)
            stroke.append(time.perf_counter() - t)
            path = os.path.join(self.folder, f"timing{run}.FCStd")
            t = time.perf_counter()
            self.doc.saveAs(path)
            save.append(time.perf_counter() - t)
            name = obj.Name
            App.closeDocument(self.doc.Name)
            t = time.perf_counter()
            self.doc = App.openDocument(path)
            reopen.append(time.perf_counter() - t)
            self.assertIsNotNone(document.painting_of(self.doc.getObject(name)))
            App.closeDocument(self.doc.Name)
            self.doc = App.newDocument("ShotpaintTest")
        figures = {k: statistics.median(v) for k, v in
                   (("create_s", create), ("stroke_20_samples_s", stroke), ("save_s", save),
                    ("reopen_s", reopen))}
        App.Console.PrintMessage(f"Shotpaint timings on the bunny (median of 3): {figures}\n")
        out = os.environ.get("SHOTPAINT_FREECAD_TIMINGS")
        if out:
            with open(out, "w") as f:
                json.dump(figures, f, indent=2)
