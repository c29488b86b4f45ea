"""GUI tests of the Shotpaint workbench, run inside FreeCAD under Xvfb:

    xvfb-run -a -s "-screen 0 1280x1024x24" freecad -t TestShotpaintGui

(own HOME, QTWEBENGINE_DISABLE_SANDBOX=1; run_gui_tests.sh does all that).
A stroke is driven with real QMouseEvents posted to the 3D view's
QOpenGLWidget, on the 69k-triangle Stanford bunny. Environment:
    SHOTPAINT_MESH_DIR      folder holding stanford-bunny.obj
    SHOTPAINT_SCREENSHOTS   where the before/after PNGs go (default: a temp dir)
    SHOTPAINT_TIMINGS       optional JSON file for the measured times
"""

import json
import os
import tempfile
import time
import unittest

import numpy as np
import FreeCAD
import FreeCADGui as Gui
from PySide2 import QtCore, QtGui, QtWidgets

MESH_DIR = os.environ.get("SHOTPAINT_MESH_DIR", "")  # run_gui_tests.sh sets it
SHOTS = os.environ.get("SHOTPAINT_SCREENSHOTS") or tempfile.mkdtemp(prefix="shotpaint_shots_")
STROKE_SAMPLES = 40


def settle(seconds=0.05):
    end = time.perf_counter() + seconds
    while time.perf_counter() < end:
        QtWidgets.QApplication.processEvents()


def mouse(widget, kind, x, y, buttons):
    button = QtCore.Qt.LeftButton if kind != QtCore.QEvent.MouseMove else QtCore.Qt.NoButton
    pos = QtCore.QPointF(x, y)
    return QtGui.QMouseEvent(kind, pos, widget.mapToGlobal(pos.toPoint()), button, buttons,
                             QtCore.Qt.NoModifier)


def shotpaint_solids(path):
    import shotpaint
    return shotpaint.CadPart.read(path).solid_count


def report_text():
    texts = [w.toPlainText() for w in Gui.getMainWindow().findChildren(QtWidgets.QTextEdit)]
    return "\n".join(texts)


class TestShotpaintGui(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        from shotpaint_freecad import document, gui_paint_tool
        cls.document, cls.tool_module = document, gui_paint_tool
        Gui.getMainWindow().showMaximized()
        Gui.activateWorkbench("ShotpaintWorkbench")
        cls.doc = FreeCAD.newDocument("ShotpaintGui")
        import Mesh
        bunny = os.path.join(MESH_DIR, "stanford-bunny.obj")
        if not os.path.isfile(bunny):
            raise RuntimeError(f"no test mesh at {bunny!r}: set SHOTPAINT_MESH_DIR")
        mesh = cls.doc.addObject("Mesh::Feature", "Bunny")
        mesh.Mesh = Mesh.Mesh(bunny)
        cls.doc.recompute()
        Gui.Selection.clearSelection()
        Gui.Selection.addSelection(mesh)
        Gui.runCommand("Shotpaint_MakePaintedPart")
        parts = [o for o in cls.doc.Objects if document.is_painted_part(o)]
        assert len(parts) == 1, "the make-painted-part command made no painted part"
        cls.part = parts[0]
        Gui.Selection.clearSelection()
        Gui.Selection.addSelection(cls.part)
        cls.view = Gui.ActiveDocument.ActiveView
        cls.view.viewTop()  # the bunny stands on +Y: seen from +Z it shows its side
        cls.view.fitAll()
        settle(0.5)
        cls.widget = gui_paint_tool.gl_widget()

    def _frame_stamps(self):
        """A list that gets the time of every frame drawing the painted part
        (a Coin callback node at the end of its view provider's root)."""
        from pivy import coin
        stamps, self.frame_starts = [], []

        def stamp(into):
            def on_traverse(user_data, action):
                if action.isOfType(coin.SoGLRenderAction.getClassTypeId()):
                    into.append(time.perf_counter())
            return on_traverse
        root = self.part.ViewObject.Proxy.root
        self._frame_nodes = []  # keep the nodes and Python callbacks alive
        for into, insert in ((self.frame_starts, lambda n: root.insertChild(n, 0)),
                             (stamps, root.addChild)):
            node, fn = coin.SoCallback(), stamp(into)
            node.setCallback(fn)
            insert(node)
            self._frame_nodes.append((node, fn))
        return stamps

    def _save_window(self, path):
        """The whole window (menus, toolbar, task panel) with the 3D view pasted
        in: a window grab leaves the OpenGL view empty."""
        main = Gui.getMainWindow()
        picture = main.grab().toImage()
        view_png = os.path.join(tempfile.mkdtemp(), "view.png")
        self.view.saveImage(view_png, self.widget.width(), self.widget.height(), "Current")
        painter = QtGui.QPainter(picture)
        painter.drawImage(self.widget.mapTo(main, QtCore.QPoint(0, 0)), QtGui.QImage(view_png))
        painter.end()
        picture.save(path)

    def test_1_workbench_is_active(self):
        self.assertEqual(Gui.activeWorkbench().name(), "ShotpaintWorkbench")
        for name in ("Shotpaint_Paint", "Shotpaint_Undo", "Shotpaint_Split"):
            self.assertIn(name, Gui.listCommands())
        self.assertIsNotNone(self.widget)
        overlay = self.part.ViewObject.Proxy.overlay
        self.assertEqual(overlay.used, 69451)  # one face per base triangle before painting

    def test_2_stroke_paints_the_faces_under_it_and_undo_clears_them(self):
        painting = self.document.painting_of(self.part)
        overlay = self.part.ViewObject.Proxy.overlay
        self.assertEqual(np.asarray(painting.material_areas())[1:].sum(), 0.0)
        Gui.Selection.clearSelection()  # else the picture shows the selection colour
        settle(0.1)
        Gui.runCommand("Shotpaint_Paint")  # acts on the document's only painted part
        settle(0.2)
        tool = self.tool_module.active_tool()
        self.assertIsNotNone(tool, "the paint command started no tool")
        self.view.saveImage(os.path.join(SHOTS, "workbench_before.png"), 1280, 960, "White")
        self._save_window(os.path.join(SHOTS, "workbench_window_before.png"))
        camera_before = self.view.getCameraNode().orientation.getValue().getValue()
        w, h = self.widget.width(), self.widget.height()
        xs = np.linspace(0.40 * w, 0.60 * w, STROKE_SAMPLES)
        y = 0.55 * h
        left = QtCore.Qt.LeftButton
        QtWidgets.QApplication.postEvent(self.widget, mouse(self.widget, QtCore.QEvent.MouseButtonPress, xs[0], y, left))
        settle(0.05)
        self.assertTrue(tool.dragging, "the press on the bunny did not start a stroke")
        latencies, renders, after_callback = [], [], []
        rebuilds_before = overlay.rebuild_count
        frames = self._frame_stamps()
        for x in xs[1:]:
            n, nf = len(tool.samples), len(frames)
            t0 = time.perf_counter()
            tool.event_sent_at = t0
            # sendEvent: delivered now; then wait for the frame showing it
            QtWidgets.QApplication.sendEvent(self.widget, mouse(self.widget, QtCore.QEvent.MouseMove, x, y, left))
            t1 = time.perf_counter()
            while len(frames) == nf and time.perf_counter() < t1 + 2.0:
                QtWidgets.QApplication.processEvents()
            # QOpenGLWidget draws into its framebuffer; the window composes it
            # on the screen in the events that follow.
            QtWidgets.QApplication.processEvents()
            QtWidgets.QApplication.processEvents()
            t2 = time.perf_counter()
            if len(tool.samples) > n and len(frames) > nf:
                latencies.append((t2 - t0) * 1e3)
                renders.append((t2 - t1) * 1e3)
                after_callback.append((t1 - tool.timings[-1]["done_at"]) * 1e3)
        piecewise = (overlay.update_count, overlay.rebuild_count)
        QtWidgets.QApplication.postEvent(self.widget, mouse(self.widget, QtCore.QEvent.MouseButtonRelease, xs[-1], y, QtCore.Qt.NoButton))
        settle(0.2)
        self.assertFalse(tool.dragging)
        self.assertEqual(Gui.Selection.getSelection(), [], "the stroke's release selected the part")
        idle = []  # FreeCAD redrawing the same picture: the frame time alone
        for _ in range(10):
            nf, t0 = len(frames), time.perf_counter()
            self.view.redraw()
            while len(frames) == nf and time.perf_counter() < t0 + 2.0:
                QtWidgets.QApplication.processEvents()
            idle.append((time.perf_counter() - t0) * 1e3)
        self.idle_frames = idle
        camera_after = self.view.getCameraNode().orientation.getValue().getValue()
        self.assertTrue(np.allclose(camera_before, camera_after), "the view rotated while painting")

        areas = np.asarray(painting.material_areas())
        self.assertGreater(areas[1], 0.0)
        self.assertEqual(areas[2:].sum(), 0.0)
        # The faces under the stroke: leaves well inside the swept sphere are
        # paint 1, leaves well outside it are still the base.
        leaves = painting.leaves()
        corners = leaves["points"][leaves["triangles"]]  # (T, 3, 3)
        samples = np.asarray(tool.samples)
        dist = np.full(corners.shape[:2], np.inf)
        for s in samples:
            dist = np.minimum(dist, np.linalg.norm(corners - s, axis=2))
        mats = leaves["materials"]
        inside = dist.max(axis=1) < 0.5 * tool.radius
        outside = dist.min(axis=1) > 1.05 * tool.radius
        self.assertGreater(inside.sum(), 100)
        self.assertTrue((mats[inside] == 1).all(), "faces under the stroke were not painted")
        self.assertTrue((mats[outside] == 0).all(), "faces away from the stroke were painted")
        # The picture shows what the kernel holds: overlay areas per material.
        xyz = overlay.coin_face_corners()
        face_area = 0.5 * np.linalg.norm(np.cross(xyz[:, 1] - xyz[:, 0], xyz[:, 2] - xyz[:, 0]), axis=1)
        import shotpaint
        shown = np.bincount(overlay.face_materials(), weights=face_area,
                            minlength=shotpaint.MATERIAL_COUNT)
        self.assertTrue(np.allclose(shown[:15], areas[:15], rtol=1e-4, atol=1e-12))
        # Each sample updated the overlay piecewise; nothing rebuilt it during the stroke.
        self.assertGreaterEqual(piecewise[0], len(latencies))
        self.assertEqual(piecewise[1], rebuilds_before)
        settle(0.2)
        self.view.saveImage(os.path.join(SHOTS, "workbench_after.png"), 1280, 960, "White")
        self._save_window(os.path.join(SHOTS, "workbench_window.png"))

        rebuilds = overlay.rebuild_count
        Gui.runCommand("Shotpaint_Undo")
        settle(0.2)
        self.assertEqual(np.asarray(painting.material_areas())[1:].sum(), 0.0)
        self.assertEqual(overlay.rebuild_count, rebuilds + 1)
        self.assertEqual(overlay.face_materials().max(), 0)
        self.view.saveImage(os.path.join(SHOTS, "workbench_undone.png"), 1280, 960, "White")
        self.after_callback = after_callback
        self._report_times(latencies, renders, tool.timings)

    def _report_times(self, latencies, renders, timings):
        def stats(values):
            v = np.asarray(values)
            return {"p50": float(np.percentile(v, 50)), "p90": float(np.percentile(v, 90)),
                    "max": float(v.max()), "n": int(len(v))}
        result = {"stroke_to_picture_ms": stats(latencies),
                  "callback_return_to_frame_drawn_ms": stats(renders),
                  "unchanged_redraw_ms": stats(self.idle_frames),
                  "callback_to_event_return_ms": stats(self.after_callback),
                  "event_to_callback_ms": stats([t["enter_s"] * 1e3 for t in timings]),
                  "pick_ms": stats([t["pick_ms"] for t in timings]),
                  "paint_and_overlay_ms": stats([t["paint_ms"] for t in timings]),
                  "view_px": [self.widget.width(), self.widget.height()],
                  "base_triangles": 69451, "screenshots": SHOTS}
        FreeCAD.Console.PrintMessage("Shotpaint GUI timings: " + json.dumps(result) + "\n")
        print("Shotpaint GUI timings:", json.dumps(result))
        if os.environ.get("SHOTPAINT_TIMINGS"):
            with open(os.environ["SHOTPAINT_TIMINGS"], "w") as f:
                json.dump(result, f, indent=1)

    def test_3_tool_leaves_navigation_radius_wheel_and_escape(self):
        Gui.runCommand("Shotpaint_Paint")
        settle(0.2)
        tool = self.tool_module.active_tool()
        strokes = self.document.painting_of(self.part).undo_count
        # A press off the part is left to the navigation: no stroke.
        QtWidgets.QApplication.postEvent(self.widget, mouse(self.widget, QtCore.QEvent.MouseButtonPress, 5, 5, QtCore.Qt.LeftButton))
        settle(0.05)
        self.assertFalse(tool.dragging)
        QtWidgets.QApplication.postEvent(self.widget, mouse(self.widget, QtCore.QEvent.MouseButtonRelease, 5, 5, QtCore.Qt.NoButton))
        settle(0.05)
        self.assertEqual(self.document.painting_of(self.part).undo_count, strokes)
        # The fast parallel-ray pick finds the point Coin's pick action finds.
        tool.verify_pick = []
        w, h = self.widget.width(), self.widget.height()
        for x in np.linspace(0.40 * w, 0.60 * w, 8):
            QtWidgets.QApplication.postEvent(self.widget, mouse(self.widget, QtCore.QEvent.MouseMove, x, 0.55 * h, QtCore.Qt.NoButton))
            settle(0.02)
        pairs = [(a, b) for a, b in tool.verify_pick if a is not None or b is not None]
        self.assertGreaterEqual(len(pairs), 6)
        for ours, theirs in pairs:
            self.assertIsNotNone(ours)
            self.assertIsNotNone(theirs)
            self.assertLess(np.linalg.norm(np.subtract(ours, theirs)), 1e-4 * tool.painting_diagonal)
        tool.verify_pick = None
        r0 = tool.radius
        centre = QtCore.QPointF(self.widget.width() / 2, self.widget.height() / 2)
        wheel = QtGui.QWheelEvent(centre, self.widget.mapToGlobal(centre.toPoint()), QtCore.QPoint(0, 0),
                                  QtCore.QPoint(0, 120), QtCore.Qt.NoButton, QtCore.Qt.ControlModifier,
                                  QtCore.Qt.NoScrollPhase, False)
        QtWidgets.QApplication.sendEvent(self.widget, wheel)
        settle(0.05)
        self.assertAlmostEqual(tool.radius, r0 * 1.1, delta=r0 * 1e-6)
        # Ctrl+Z and Ctrl+Shift+Z are FreeCAD's Edit > Undo and Redo (the tool
        # leaves the shortcut to them), and they reach the painting.
        painting = self.document.painting_of(self.part)
        centre = painting.base_points[painting.base_triangles[30000]].mean(axis=0)
        self.document.paint(self.part, [centre], painting.diagonal * 0.03, 1)
        painted = np.asarray(painting.material_areas())[1]
        self.assertGreater(painted, 0.0)
        self.assertTrue(self.doc.UndoNames[0].startswith("Shotpaint: stroke"), self.doc.UndoNames[:1])
        self.assertFalse(self._shortcut_taken(QtCore.Qt.ControlModifier))
        for command, expected in (("Std_Undo", 0.0), ("Std_Redo", painted)):
            Gui.runCommand(command)
            settle(0.05)
            self.assertEqual(np.asarray(painting.material_areas())[1], expected, command)
        # In the middle of a stroke the tool takes the shortcut from FreeCAD
        # (and does nothing with it).
        tool.dragging = True
        try:
            self.assertTrue(self._shortcut_taken(QtCore.Qt.ControlModifier))
        finally:
            tool.dragging = False
        self.document.undo(self.part)
        self.widget.setFocus()
        QtWidgets.QApplication.postEvent(self.widget, QtGui.QKeyEvent(QtCore.QEvent.KeyPress, QtCore.Qt.Key_Escape, QtCore.Qt.NoModifier))
        settle(0.3)
        self.assertIsNone(self.tool_module.active_tool(), "Esc did not end the paint tool")

    def _shortcut_taken(self, mods):
        """Whether the tool takes Ctrl+Z (with mods) from FreeCAD's shortcut,
        as Qt asks it with a shortcut-override event."""
        override = QtGui.QKeyEvent(QtCore.QEvent.ShortcutOverride, QtCore.Qt.Key_Z, mods)
        override.ignore()
        QtWidgets.QApplication.sendEvent(self.widget, override)
        return override.isAccepted()

    def test_4_bad_selection_gives_one_message_and_no_crash(self):
        group = self.doc.addObject("App::DocumentObjectGroup", "NotAPart")
        before = len(self.doc.Objects)
        Gui.Selection.clearSelection()
        Gui.Selection.addSelection(group)
        seen = report_text().count("Shotpaint:")
        Gui.runCommand("Shotpaint_MakePaintedPart")
        settle(0.3)
        self.assertEqual(len(self.doc.Objects), before, "a painted part was made from a group")
        new = report_text().split("\n")
        messages = [l for l in new if "NotAPart" in l and "Shotpaint:" in l]
        self.assertEqual(len(messages), 1, f"expected one message, got {messages}")
        self.assertIn("neither a mesh nor a solid", messages[0])
        self.assertGreaterEqual(report_text().count("Shotpaint:"), seen + 1)
        Gui.Selection.clearSelection()
        Gui.Selection.addSelection(self.part)

    def test_5_panels_open_and_the_palette_grows(self):
        from shotpaint_freecad import palette
        Gui.Selection.clearSelection()
        Gui.Selection.addSelection(self.part)
        for command in ("Shotpaint_Boundaries", "Shotpaint_Split", "Shotpaint_Export", "Shotpaint_Paint"):
            Gui.runCommand(command)
            settle(0.1)
            self.assertIsNotNone(Gui.Control.activeDialog(), f"{command} opened no panel")
        panel = self.tool_module.active_tool()
        self.assertIsNotNone(panel)
        count = len(palette.materials_of(self.part))
        from shotpaint_freecad import gui_panels
        paint_panel = gui_panels.PaintPanel(self.part)
        paint_panel._add()
        self.assertEqual(len(palette.materials_of(self.part)), count + 1)
        self.assertEqual(paint_panel.palette.count(), count + 1)
        Gui.Control.closeDialog()
        self.tool_module.stop_active_tool()
        settle(0.1)
        self.assertIsNone(self.tool_module.active_tool())
        # The boundaries panel traces a painted dab into wires.
        painting = self.document.painting_of(self.part)
        centre = painting.base_points[painting.base_triangles[20000]].mean(axis=0)
        self.document.paint(self.part, [centre], painting.diagonal * 0.03, 1)
        boundaries = gui_panels.BoundariesPanel(self.part)
        boundaries._guarded("Trace boundaries", boundaries._trace)
        self.assertRegex(boundaries.status.text(), r"^[1-9]\d* boundary wires made")
        self.document.undo(self.part)

    def test_5s_the_simulated_stylus_led_by_the_mouse_pushes_back_and_paints(self):
        from shotpaint_freecad import gui_stylus
        self.assertIn("Shotpaint_Stylus", Gui.listCommands())
        painting = self.document.painting_of(self.part)
        before = np.asarray(painting.material_areas())[1:].sum()
        strokes = painting.undo_count
        Gui.Selection.clearSelection()
        # A watchdog above this VM's host stalls, so the test does not depend on them.
        tool = gui_stylus.start_stylus(self.part, device="sim", watchdog_ms=100.0)
        self.assertIs(self.tool_module.active_tool(), tool)
        settle(0.3)
        w, h = self.widget.width(), self.widget.height()
        xs = np.linspace(0.44 * w, 0.56 * w, 24)
        y = 0.55 * h
        left = QtCore.Qt.LeftButton
        QtWidgets.QApplication.postEvent(self.widget, mouse(self.widget, QtCore.QEvent.MouseButtonPress, xs[0], y, left))
        settle(0.3)  # the hand reaches the surface
        forces, normals = [], []
        for x in xs:
            QtWidgets.QApplication.sendEvent(self.widget, mouse(self.widget, QtCore.QEvent.MouseMove, x, y, left))
            settle(0.05)
            state = tool.session.state()
            if state["contact"]:
                forces.append(state["force"])
                normals.append(state["normal"])
        QtWidgets.QApplication.postEvent(self.widget, mouse(self.widget, QtCore.QEvent.MouseButtonRelease, xs[-1], y, QtCore.Qt.NoButton))
        settle(0.4)  # the hand lifts off
        self.tool_module.stop_active_tool()
        report = tool.report
        self.assertIsNotNone(report)
        self.assertFalse(report["faulted"], report["stop_reason"])
        self.assertGreater(report["ticks"], 500)
        self.assertGreater(report["samples_painted"], 5)
        self.assertGreater(np.asarray(painting.material_areas())[1:].sum(), before)
        self.assertGreater(painting.undo_count, strokes)  # the stylus's strokes can be undone
        # The surface pushes the stylus back towards the viewer: the contact
        # normals face the camera, and so does the force on the whole (friction
        # adds a push along the surface against the drag).
        self.assertGreater(len(forces), 5, "the stylus never touched the bunny")
        into = np.array(tuple(self.view.getViewDirection()), dtype=float)
        into /= np.linalg.norm(into)
        self.assertTrue(all(np.dot(n, into) < 0 for n in normals))
        self.assertLess(np.dot(np.mean(forces, axis=0), into), 0.0)
        settle(0.3)  # the report view shows new lines on its next event round
        self.assertIn("stylus stopped", report_text())
        # Each stylus stroke is a step of the document's history as soon as it
        # ends: Edit > Undo takes them back one by one, to the area before.
        kernel_steps = painting.undo_count - strokes
        after = np.asarray(painting.material_areas())[1:].sum()
        stylus_steps = 0
        while self.doc.UndoNames and self.doc.UndoNames[0].startswith("Shotpaint: stylus stroke"):
            stylus_steps += 1
            self.doc.undo() if stylus_steps > 1 else Gui.runCommand("Std_Undo")
        self.assertTrue(0 < stylus_steps <= kernel_steps, (stylus_steps, kernel_steps))
        settle(0.1)
        self.assertEqual(np.asarray(painting.material_areas())[1:].sum(), before)
        self.assertEqual(painting.undo_count, strokes)
        for _ in range(stylus_steps):
            Gui.runCommand("Std_Redo")
        settle(0.1)
        self.assertAlmostEqual(np.asarray(painting.material_areas())[1:].sum(), after, places=12)

    def test_5t_split_panel_splits_and_cancels_and_export_panel_writes(self):
        import Part
        from shotpaint_freecad import gui_panels
        box = self.doc.addObject("Part::Feature", "Box")
        box.Shape = Part.makeBox(80, 40, 20)
        self.doc.recompute()
        part = self.document.create_painted_part(self.doc, box)
        self.document.paint(part, [[34.0 + 3.0 * k, 20.0, 20.0] for k in range(5)], 6.0, 1)
        panel = gui_panels.SplitPanel(part)
        panel.thickness.setValue(2.0)
        # Cancel: the progress dialog says cancelled at the first step.
        real = QtWidgets.QProgressDialog.wasCanceled
        QtWidgets.QProgressDialog.wasCanceled = lambda dialog: True
        try:
            panel._guarded("Split", panel._run)
        finally:
            QtWidgets.QProgressDialog.wasCanceled = real
        settle(0.1)
        self.assertEqual(panel.status.text(), "Split cancelled.")
        self.assertEqual(part.SplitReport, "")
        # Run to the end: two valid bodies, the report shown.
        panel._guarded("Split", panel._run)
        settle(0.1)
        self.assertEqual(panel.status.text(), "2 bodies made.")
        self.assertIn("valid", panel.report.toPlainText())
        bodies = part.BodyGroup.Group
        self.assertEqual(len(bodies), 2)
        self.assertTrue(all(b.Shape.isValid() for b in bodies))
        self.assertAlmostEqual(sum(b.Shape.Volume for b in bodies), 80 * 40 * 20, delta=80 * 40 * 20 * 1e-4)
        # Export through the panel, its file dialog answered with a path.
        folder = tempfile.mkdtemp()
        export = gui_panels.ExportPanel(part)
        real_dialog = QtWidgets.QFileDialog.getSaveFileName
        for name in ("bodies.step", "bodies.3mf"):
            path = os.path.join(folder, name)
            QtWidgets.QFileDialog.getSaveFileName = staticmethod(lambda *a, **k: (path, ""))
            try:
                export._guarded("Export", lambda: export._export(""))
            finally:
                QtWidgets.QFileDialog.getSaveFileName = real_dialog
            self.assertTrue(os.path.getsize(path) > 0, name)
            self.assertIn(name, export.status.text())
        self.assertEqual(shotpaint_solids(os.path.join(folder, "bodies.step")), 2)

    def _hover(self, tool, x, y):
        """The surface point the tool's cursor marks under pixel (x, y), or None."""
        from pivy import coin
        QtWidgets.QApplication.sendEvent(
            self.widget, mouse(self.widget, QtCore.QEvent.MouseMove, x, y, QtCore.Qt.NoButton))
        settle(0.02)
        cursor = tool.vp.cursor
        if cursor.switch.whichChild.getValue() != coin.SO_SWITCH_ALL:
            return None
        return np.array(cursor.translation.translation.getValue().getValue())

    def _screen(self, p):
        """The widget pixel (Qt's, from the top left) showing the point p.
        getPointOnScreen counts the GL viewport's device pixels from the bottom."""
        vw, vh = self.view.getSize()
        scale = vw / self.widget.width()
        x, y = self.view.getPointOnScreen(FreeCAD.Vector(*p))
        return np.array([x / scale, (vh - y) / scale], dtype=float)

    def _only_the_bunny_in_view(self):
        """Hide everything but the painted bunny and fit the top view to it;
        shows it all again when the test ends."""
        visible = [o for o in self.doc.Objects if o.ViewObject is not None and o.ViewObject.Visibility]
        for o in visible:
            o.ViewObject.Visibility = o is self.part
        self.view.viewTop()
        self.view.fitAll()
        settle(0.2)
        self.addCleanup(lambda: [setattr(o.ViewObject, "Visibility", True) for o in visible])

    def test_3o_an_object_in_front_hides_the_part_from_the_tool(self):
        import Part
        self._only_the_bunny_in_view()
        Gui.Selection.clearSelection()
        tool = self.tool_module.start_tool(self.part)
        self.addCleanup(self.tool_module.stop_active_tool)
        painting = self.document.painting_of(self.part)
        radius = 0.02 * painting.diagonal
        centre = self._open_patch(tool, radius)
        self.assertIsNotNone(centre)
        px = self._screen(centre)
        self.assertIsNotNone(self._hover(tool, *px), "the bunny is not under the cursor")
        size = 0.1 * painting.diagonal
        top = tool.picker.points[:, 2].max()
        box = self.doc.addObject("Part::Feature", "InFront")  # between the camera and the bunny
        box.Shape = Part.makeBox(size, size, size, FreeCAD.Vector(centre[0] - size / 2,
                                                                  centre[1] - size / 2, top + size))
        self.doc.recompute()
        settle(0.2)
        left = QtCore.Qt.LeftButton
        strokes = painting.undo_count
        container = self.doc.addObject("App::Part", "Holder")
        for shown, paints in ((True, False), (False, True), ("in a hidden App::Part", True)):
            if shown == "in a hidden App::Part":  # drawn nowhere, though itself visible
                container.addObject(box)
                container.ViewObject.Visibility = False
                shown = box.ViewObject.Visibility = True
            else:
                box.ViewObject.Visibility = shown
            # Two clicks in a row on one spot would make a double click.
            settle(QtWidgets.QApplication.doubleClickInterval() / 1000.0 + 0.1)
            QtWidgets.QApplication.postEvent(self.widget, mouse(self.widget, QtCore.QEvent.MouseButtonPress, px[0], px[1], left))
            settle(0.1)
            self.assertEqual(tool.dragging, paints, f"box shown: {shown}, container: {box.InList}")
            QtWidgets.QApplication.postEvent(self.widget, mouse(self.widget, QtCore.QEvent.MouseButtonRelease, px[0], px[1], QtCore.Qt.NoButton))
            settle(0.1)
            self.assertEqual(self._hover(tool, *px) is not None, paints, f"box shown: {shown}")
        # The two dabs where the box was not drawn: the second, on the first, changed nothing.
        self.assertEqual(painting.undo_count, strokes + 1)
        self.document.undo(self.part)
        container.removeObject(box)
        self.doc.removeObject(box.Name)
        self.doc.removeObject(container.Name)
        Gui.Selection.clearSelection()

    @staticmethod
    def _save_side_by_side(path, pictures, centre, size):
        """Squares of `size` pixels about `centre` cut from each picture, side by side, 320 px high."""
        size = int(size)
        x, y = int(centre[0] - size / 2), int(centre[1] - size / 2)
        tiles = [QtGui.QImage(p).copy(x, y, size, size).scaled(320, 320) for p in pictures]
        out = QtGui.QImage(320 * len(tiles) + 8 * (len(tiles) - 1), 320, QtGui.QImage.Format_RGB32)
        out.fill(QtGui.QColor("white"))
        painter = QtGui.QPainter(out)
        for i, tile in enumerate(tiles):
            painter.drawImage(i * 328, 0, tile)
        painter.end()
        out.save(path)

    def _open_patch(self, tool, radius):
        """A surface point facing the camera with surface all round it (rays
        1.5 radii off hit at nearly the same depth), on the bunny's lower back
        half, away from the other tests' paint; None if there is none."""
        points = tool.picker.points
        lo, hi = points.min(axis=0), points.max(axis=0)
        into = np.array(tuple(self.view.getViewDirection()), dtype=float)
        into /= np.linalg.norm(into)
        start = hi[2] + 1.0  # the view looks down -Z (viewTop)
        for fx in np.linspace(0.75, 0.55, 5):
            for fy in np.linspace(0.25, 0.40, 4):
                x, y = lo[0] + fx * (hi[0] - lo[0]), lo[1] + fy * (hi[1] - lo[1])
                hits = [tool.picker.pick([x + dx, y + dy, start], into)
                        for dx, dy in ((0, 0), (1.5 * radius, 0), (-1.5 * radius, 0),
                                       (0, 1.5 * radius), (0, -1.5 * radius))]
                if all(hits) and np.ptp([p[2] for p, _ in hits]) < radius:
                    return np.array(hits[0][0])
        return None

    def _drag(self, tool, a, b, steps=16, shot=None):
        left = QtCore.Qt.LeftButton
        QtWidgets.QApplication.postEvent(
            self.widget, mouse(self.widget, QtCore.QEvent.MouseButtonPress, a[0], a[1], left))
        settle(0.05)
        self.assertTrue(tool.dragging, "the press on the part started no line")
        for t in np.linspace(0.0, 1.0, steps)[1:]:
            x, y = (1 - t) * np.asarray(a) + t * np.asarray(b)
            QtWidgets.QApplication.sendEvent(self.widget, mouse(self.widget, QtCore.QEvent.MouseMove, x, y, left))
            settle(0.01)
        if shot:  # at the widget's size, so that widget pixels are picture pixels
            self.view.saveImage(shot, self.widget.width(), self.widget.height(), "White")
        QtWidgets.QApplication.postEvent(
            self.widget, mouse(self.widget, QtCore.QEvent.MouseButtonRelease, b[0], b[1], QtCore.Qt.NoButton))
        settle(0.2)

    def test_5u_trim_tool_notches_a_dab_and_repaint_makes_meshes(self):
        from shotpaint_freecad import gui_panels
        import shotpaint
        painting = self.document.painting_of(self.part)
        Gui.Selection.clearSelection()
        self._only_the_bunny_in_view()  # the split test added a box 500 times its size
        panel = gui_panels.show_panel(gui_panels.BoundariesPanel(self.part))
        panel.region.setCurrentIndex(panel.region.findData(3))
        panel.trim_button.setChecked(True)
        tool = self.tool_module.active_tool()
        self.assertEqual((type(tool).__name__, tool.region), ("TrimTool", 3))
        radius = 0.04 * painting.diagonal
        centre = self._open_patch(tool, radius)
        self.assertIsNotNone(centre, "no open patch of the bunny faces the camera")
        screen = self._screen
        hit = self._hover(tool, *screen(centre))
        self.assertIsNotNone(hit, "the cursor is not on the part where getPointOnScreen says")
        self.assertLess(np.linalg.norm(hit - centre), 0.15 * radius)  # a pixel or two
        self.document.paint(self.part, [centre], radius, 3)
        before = np.asarray(painting.material_areas())[3]
        curves = [c for c in shotpaint.boundaries(painting) if 3 in (c.left, c.right)]
        self.assertEqual(len(curves), 1)
        pixels = np.array([screen(p) for p in curves[0].points])
        c0 = screen(centre)
        angle = np.degrees(np.arctan2(pixels[:, 1] - c0[1], pixels[:, 0] - c0[0]))
        ends = [pixels[np.argmin(np.abs(angle - a))] for a in (-40.0, 40.0)]
        for end in ends:  # both ends are on view: the cursor lands on the boundary
            hit = self._hover(tool, *end)
            self.assertIsNotNone(hit)
            self.assertLess(np.min(np.linalg.norm(curves[0].points - hit, axis=1)), 0.02 * radius * 5)
        # Press on the boundary, drag the chord, release on the boundary: the cap goes.
        during = os.path.join(tempfile.mkdtemp(), "during.png")
        self._drag(tool, ends[0], ends[1], shot=during)
        self.assertEqual(len(tool.results), 1, panel.status.text())
        result = tool.results[0]
        self.assertGreater(result["trimmed"], 0)
        self.assertEqual(result["other"], 0)
        after = np.asarray(painting.material_areas())[3]
        self.assertTrue(0.02 * before < before - after < 0.15 * before, (before, after))
        self.assertTrue(panel.status.text().startswith("Trimmed:"), panel.status.text())
        settle(0.1)
        after_png = os.path.join(tempfile.mkdtemp(), "after.png")
        self.view.saveImage(after_png, self.widget.width(), self.widget.height(), "White")
        self._save_side_by_side(os.path.join(SHOTS, "workbench_trim.png"), (during, after_png), c0,
                                4.0 * np.linalg.norm(pixels - c0, axis=1).max())
        from pivy import coin
        self.assertEqual(self.part.ViewObject.Proxy.line.switch.whichChild.getValue(), coin.SO_SWITCH_NONE)
        overlay = self.part.ViewObject.Proxy.overlay
        xyz = overlay.coin_face_corners()
        face_area = 0.5 * np.linalg.norm(np.cross(xyz[:, 1] - xyz[:, 0], xyz[:, 2] - xyz[:, 0]), axis=1)
        shown = np.bincount(overlay.face_materials(), weights=face_area, minlength=16)
        areas = np.asarray(painting.material_areas())
        self.assertTrue(np.allclose(shown[:15], areas[:15], rtol=1e-4, atol=1e-12),
                        "the view does not show the trimmed painting")
        # Edit > Undo (Ctrl+Z) takes the trim back exactly.
        self.assertTrue(self.doc.UndoNames[0].startswith("Shotpaint: trim"), self.doc.UndoNames[:1])
        Gui.runCommand("Std_Undo")
        settle(0.1)
        self.assertAlmostEqual(np.asarray(painting.material_areas())[3] / before, 1.0, places=12)
        # A drag from the dab's middle is refused with the reason; nothing changes.
        codes = painting.to_codes()
        self._drag(tool, c0, 0.5 * (c0 + ends[1]))
        self.assertEqual(len(tool.results), 1)
        self.assertTrue(panel.status.text().startswith("Not trimmed:"), panel.status.text())
        self.assertEqual(painting.to_codes(), codes)
        settle(0.2)
        self.assertIn("trimming failed", report_text())
        # Repaint to the smooth curves: a mesh per material, the dab's as large as the region.
        panel._guarded("Repaint to smooth curves", panel._repaint)
        self.assertTrue(panel.status.text().startswith("Repainted"), panel.status.text())
        meshes = {m.ShotpaintMaterial: m for m in self.part.RepaintGroup.Group}
        self.assertIn(3, meshes)
        # Its edge is the smooth curve through the staircase's key points, inside
        # the brush's sphere; the staircase and the curve differ by about half
        # a leaf (d' = R / 10) all round: some 10 % of the area either way.
        corners = np.array([(p.x, p.y, p.z) for p in meshes[3].Mesh.Points])
        self.assertLess(np.linalg.norm(corners - centre, axis=1).max(), 1.02 * radius)
        self.assertTrue(0.9 < meshes[3].Mesh.Area / before < 1.15, meshes[3].Mesh.Area / before)
        # Esc ends the trim and leaves the boundaries panel open.
        self.widget.setFocus()
        QtWidgets.QApplication.postEvent(self.widget, QtGui.QKeyEvent(QtCore.QEvent.KeyPress, QtCore.Qt.Key_Escape, QtCore.Qt.NoModifier))
        settle(0.3)
        self.assertIsNone(self.tool_module.active_tool())
        self.assertFalse(panel.trim_button.isChecked())
        self.assertIsNotNone(Gui.Control.activeDialog())
        Gui.Control.closeDialog()
        self.document.undo(self.part)  # the dab
        settle(0.1)

    def test_6_reopened_document_shows_its_painting(self):
        painting = self.document.painting_of(self.part)
        centre = painting.base_points[painting.base_triangles[1000]].mean(axis=0)
        self.document.paint(self.part, [centre], painting.diagonal * 0.03, 2)
        areas = np.asarray(painting.material_areas())
        self.assertGreater(areas[2], 0.0)
        path = os.path.join(tempfile.mkdtemp(), "painted_bunny.FCStd")
        self.doc.saveAs(path)
        FreeCAD.closeDocument(self.doc.Name)
        settle(0.2)
        doc = FreeCAD.openDocument(path)
        settle(0.5)
        try:
            part = [o for o in doc.Objects if self.document.is_painted_part(o)][0]
            overlay = part.ViewObject.Proxy.overlay
            xyz = overlay.coin_face_corners()
            face_area = 0.5 * np.linalg.norm(np.cross(xyz[:, 1] - xyz[:, 0], xyz[:, 2] - xyz[:, 0]), axis=1)
            shown = np.bincount(overlay.face_materials(), weights=face_area, minlength=16)
            self.assertTrue(np.allclose(shown[:15], areas[:15], rtol=1e-4, atol=1e-12),
                            "the reopened part does not show its painting")
        finally:
            FreeCAD.closeDocument(doc.Name)

    def test_7_deleting_the_part_or_closing_its_document_ends_the_tool(self):
        import Part
        from shotpaint_freecad import gui_stylus
        for how in ("delete", "close", "stylus", "delete, then undo the delete"):
            doc = FreeCAD.newDocument(f"Gone_{len(how)}")
            box = doc.addObject("Part::Feature", "Box")
            box.Shape = Part.makeBox(10, 10, 10)
            doc.recompute()
            part = self.document.create_painted_part(doc, box)
            name = part.Name
            self.document.paint(part, [[5.0, 5.0, 10.0]], 2.0, 1)  # a step before the tool
            part.ActiveMaterial = 2  # what the tool paints
            Gui.Selection.clearSelection()
            settle(0.2)
            if how == "stylus":
                tool = gui_stylus.start_stylus(part, device="sim", watchdog_ms=100.0)
                settle(0.2)
            else:
                tool = self.tool_module.start_tool(part)
                tool._press((5.0, 5.0, 10.0))  # a stroke under way
                self.assertTrue(tool.dragging)
            seen = report_text()
            marks = (seen.count("failed"), seen.count("Traceback"))
            if how == "close":
                FreeCAD.closeDocument(doc.Name)
            elif how.endswith("undo the delete"):
                doc.openTransaction("Delete")  # as Edit > Delete does
                doc.removeObject(part.Name)
                doc.commitTransaction()
            else:
                doc.removeObject(part.Name)
            settle(0.3)
            self.assertIsNone(self.tool_module.active_tool(), how)
            self.assertFalse(tool.dragging, how)
            if how == "stylus":
                self.assertIsNotNone(tool.report)
                self.assertFalse(tool.session.state()["running"])
            now = report_text()
            self.assertEqual((now.count("failed"), now.count("Traceback")), marks, now[-600:])
            if how.endswith("undo the delete"):
                # The part comes back with what was recorded, not the dropped stroke,
                # and its history is still in step.
                doc.undo()
                back = doc.getObject(name)
                painting = self.document.painting_of(back)
                areas = np.asarray(painting.material_areas())
                self.assertGreater(areas[1], 0.0)
                self.assertEqual(areas[2:].sum(), 0.0)
                self.assertTrue(self.document.undo(back))
                self.assertEqual(np.asarray(painting.material_areas())[1:].sum(), 0.0)
            if how != "close":
                FreeCAD.closeDocument(doc.Name)
                settle(0.1)
