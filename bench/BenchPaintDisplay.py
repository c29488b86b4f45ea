"""The stroke-to-picture time of the workbench's paint tool, in the real
FreeCAD 0.20.2 GUI (run by bench/freecad_paint_display.sh under Xvfb; a
reported run, never a test).

For each mesh (the 69k-triangle bunny, and the same subdivided twice at its
edge midpoints: 1.1M triangles) it measures, in one FreeCAD:
- the frame: FreeCAD redrawing the view unchanged with nothing shown, with
  FreeCAD's own display of the mesh, and with the painted part's overlay; and
  the overlay's frame right after a sample changed it (no mouse event);
- strokes of real mouse events across the part: each move event sent to the
  3D view, the paint tool's work in it (pick, kernel sample, overlay update),
  and the time until the frame showing it has been drawn.
Results: a table on stdout and JSON in SHOTPAINT_BENCH_OUT.
"""

import json
import os
import statistics
import time
import unittest

import numpy as np
import FreeCAD
import FreeCADGui as Gui
from PySide2 import QtCore, QtGui, QtWidgets

SAMPLES = int(os.environ.get("SHOTPAINT_BENCH_SAMPLES", "30"))


def settle(seconds):
    end = time.perf_counter() + seconds
    while time.perf_counter() < end:
        QtWidgets.QApplication.processEvents()


def midpoint_subdivision(points, triangles):
    """Each triangle into four at its edge midpoints (shared between neighbours)."""
    edges = np.sort(np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]]), axis=1)
    unique, inverse = np.unique(edges, axis=0, return_inverse=True)
    mids = len(points) + inverse.reshape(3, -1).T  # midpoint ids of edges ab, bc, ca
    points = np.vstack([points, 0.5 * (points[unique[:, 0]] + points[unique[:, 1]])])
    a, b, c = triangles.T
    ab, bc, ca = mids.T
    out = np.vstack([np.column_stack(t) for t in ((a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca))])
    return points, out


def stats(values):
    v = np.asarray(values, dtype=float)
    return {"p50": float(np.percentile(v, 50)), "p90": float(np.percentile(v, 90)),
            "max": float(v.max()), "n": int(len(v))}


class BenchPaintDisplay(unittest.TestCase):
    def test_measure(self):
        import Mesh
        import shotpaint
        from pivy import coin
        from shotpaint_freecad import document, gui_paint_tool
        Gui.getMainWindow().showMaximized()
        Gui.activateWorkbench("ShotpaintWorkbench")
        points, triangles = shotpaint.read_mesh(os.environ["SHOTPAINT_BENCH_MESH"])
        meshes = [("bunny", points, triangles)]
        if os.environ.get("SHOTPAINT_BENCH_BIG", "1") != "0":
            big = midpoint_subdivision(*midpoint_subdivision(points, triangles))
            meshes.append(("bunny subdivided", *big))
        results = []
        for label, pts, tris in meshes:
            doc = FreeCAD.newDocument("Bench")
            source = doc.addObject("Mesh::Feature", "Source")
            source.Mesh = Mesh.Mesh(([FreeCAD.Vector(*p) for p in pts.tolist()],
                                     [tuple(t) for t in tris.tolist()]))
            doc.recompute()
            part = document.create_painted_part(doc, source)
            view = Gui.ActiveDocument.ActiveView
            view.viewTop()
            view.fitAll()
            settle(0.5)
            widget = gui_paint_tool.gl_widget()
            frames = []

            def on_traverse(user_data, action):
                if action.isOfType(coin.SoGLRenderAction.getClassTypeId()):
                    frames.append(time.perf_counter())
            stamp = coin.SoCallback()
            stamp.setCallback(on_traverse)
            view.getSceneGraph().addChild(stamp)

            def wait_frame(count, limit=10.0):
                t0 = time.perf_counter()
                while len(frames) == count and time.perf_counter() < t0 + limit:
                    QtWidgets.QApplication.processEvents()

            def idle(repeats=10):
                out = []
                for _ in range(repeats):
                    n, t0 = len(frames), time.perf_counter()
                    view.redraw()
                    wait_frame(n)
                    QtWidgets.QApplication.processEvents()  # as after a stroke's move: the window shows it
                    out.append((time.perf_counter() - t0) * 1e3)
                return stats(out[2:])
            shown = {}
            for what, source_on, part_on in (("nothing", False, False), ("freecad_mesh", True, False),
                                             ("overlay", False, True)):
                source.ViewObject.Visibility, part.ViewObject.Visibility = source_on, part_on
                settle(0.3)
                shown[what] = idle()
            # A frame after the kernel and the overlay took a sample, no mouse
            # event involved: what our changes cost Coin to draw.
            picker = gui_paint_tool.ParallelRayPicker(pts, tris)
            lo, hi = pts.min(axis=0), pts.max(axis=0)
            into = np.array(tuple(view.getViewDirection()), dtype=float)
            after_sample = []
            document.begin_stroke(part)
            for x in np.linspace(lo[0] + 0.3 * (hi[0] - lo[0]), lo[0] + 0.7 * (hi[0] - lo[0]), 14):
                hit = picker.pick([x, 0.5 * (lo[1] + hi[1]), hi[2] + 1.0], into)
                if hit is None:
                    continue
                document.add_sample(part, hit[0], 0.02 * np.linalg.norm(hi - lo), 2)
                n, t0 = len(frames), time.perf_counter()
                view.redraw()
                wait_frame(n)
                QtWidgets.QApplication.processEvents()
                after_sample.append((time.perf_counter() - t0) * 1e3)
            document.end_stroke(part)
            document.undo(part)
            shown["overlay_after_a_sample"] = stats(after_sample[2:])
            painting = document.painting_of(part)
            kernel_ms = []
            real_add = painting.add_sample

            def timed_add(*args):  # the kernel's share of the tool's work
                t = time.perf_counter()
                result = real_add(*args)
                kernel_ms.append((time.perf_counter() - t) * 1e3)
                return result
            painting.add_sample = timed_add
            Gui.Selection.clearSelection()
            w, h = widget.width(), widget.height()
            left = QtCore.Qt.LeftButton

            def mouse(kind, x, y, buttons):
                button = left if kind != QtCore.QEvent.MouseMove else QtCore.Qt.NoButton
                pos = QtCore.QPointF(x, y)
                return QtGui.QMouseEvent(kind, pos, widget.mapToGlobal(pos.toPoint()), button, buttons,
                                         QtCore.Qt.NoModifier)

            def stroke(tool, y, into):
                """One stroke of SAMPLES moves across the view at row y."""
                xs = np.linspace(0.40 * w, 0.60 * w, SAMPLES + 1)
                QtWidgets.QApplication.postEvent(widget, mouse(QtCore.QEvent.MouseButtonPress, xs[0], y, left))
                settle(0.2)
                for x in xs[1:]:
                    n, nf = len(tool.samples), len(frames)
                    t0 = time.perf_counter()
                    tool.event_sent_at = t0
                    QtWidgets.QApplication.sendEvent(widget, mouse(QtCore.QEvent.MouseMove, x, y, left))
                    t1 = time.perf_counter()
                    wait_frame(nf)
                    QtWidgets.QApplication.processEvents()
                    if len(tool.samples) > n:
                        t2 = time.perf_counter()
                        last = tool.timings[-1]
                        into["stroke_to_picture"].append((t2 - t0) * 1e3)
                        into["event_to_callback"].append(last["enter_s"] * 1e3)
                        into["pick"].append(last["pick_ms"])
                        into["kernel_and_overlay"].append(last["paint_ms"])
                        into["callback_to_return"].append((t1 - last["done_at"]) * 1e3)
                        into["return_to_frame"].append((t2 - t1) * 1e3)
                QtWidgets.QApplication.postEvent(widget, mouse(QtCore.QEvent.MouseButtonRelease, xs[-1], y, QtCore.Qt.NoButton))
                settle(0.3)
            # Two strokes, on two rows.
            phases = {k: [] for k in ("stroke_to_picture", "event_to_callback", "pick",
                                      "kernel_and_overlay", "callback_to_return", "return_to_frame")}
            tool = gui_paint_tool.start_tool(part)
            gui_paint_tool.set_active_tool(tool)
            settle(0.3)
            for row in (0.50, 0.60):
                stroke(tool, row * h, phases)
            gui_paint_tool.stop_active_tool()
            del painting.add_sample
            painted = float(np.asarray(document.painting_of(part).material_areas())[1])
            results.append({"mesh": label, "triangles": int(len(tris)), "view_px": [w, h],
                            "frame_ms": shown, "kernel_ms": stats(kernel_ms[1:]),
                            "phases_ms": {k: stats(v) for k, v in phases.items()},
                            "painted_area": painted})
            self.assertGreater(len(phases["stroke_to_picture"]), SAMPLES,
                               f"the strokes missed the {label}")
            FreeCAD.closeDocument(doc.Name)
            settle(0.3)
        lines = ["| mesh | triangles | frame: nothing / FreeCAD's mesh / overlay / overlay after a sample (p50 ms) | kernel sample p50 / p90 ms |",
                 "|---|---|---|---|"]
        for r in results:
            f, k = r["frame_ms"], r["kernel_ms"]
            lines.append(f"| {r['mesh']} | {r['triangles']:,} | {f['nothing']['p50']:.1f} / "
                         f"{f['freecad_mesh']['p50']:.1f} / {f['overlay']['p50']:.1f} / "
                         f"{f['overlay_after_a_sample']['p50']:.1f} | {k['p50']:.2f} / {k['p90']:.2f} |")
        lines += ["", "| mesh | stroke to picture p50 / p90 / max ms | event to our code p50 | "
                  "pick p50 | kernel + overlay p50 / p90 | our return to frame drawn p50 |",
                  "|---|---|---|---|---|---|"]
        for r in results:
            d = r["phases_ms"]
            s = d["stroke_to_picture"]
            lines.append(f"| {r['mesh']} | {s['p50']:.1f} / {s['p90']:.1f} / {s['max']:.1f} | "
                         f"{d['event_to_callback']['p50']:.1f} | {d['pick']['p50']:.2f} | "
                         f"{d['kernel_and_overlay']['p50']:.1f} / {d['kernel_and_overlay']['p90']:.1f} | "
                         f"{d['return_to_frame']['p50']:.1f} |")
        print("\n".join(lines))
        out = os.environ.get("SHOTPAINT_BENCH_OUT")
        if out:
            with open(out, "w") as handle:
                json.dump(results, handle, indent=1)
