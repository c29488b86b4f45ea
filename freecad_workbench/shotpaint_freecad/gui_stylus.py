"""Painting with a stylus in the 3D view: a shotpaint.HapticSession on the
painted part. The force loop runs on its own thread; a 30 Hz timer here
paints what the stylus touched and moves the brush avatar to it.

With the simulated device the mouse leads the simulated hand: press on the
part and drag, and the hand presses into the surface under the cursor (half
a radius deep along the view) and paints while the button is held; released,
it lifts two radii off. A real device (Falcon, SpaceMouse, Touch) that cannot
be opened falls back to the simulated one, with a message.
"""

import numpy as np
import FreeCAD
import FreeCADGui as Gui
from PySide2 import QtCore

import shotpaint

from . import document, gui_paint_tool

FRAME_MS = 33  # the paint loop's period


class StylusTool(gui_paint_tool.PaintTool):
    """The paint tool's picking and cursor, with a haptic session doing the painting."""

    action = "stylus painting"
    busy = True  # the session paints strokes of its own until it stops
    greeting = "the stylus paints where it touches the part; Esc ends."

    def __init__(self, obj, device="sim", on_radius=None, **session_options):
        super().__init__(obj, on_radius=on_radius)
        try:
            self.session = document.start_haptics(obj, device=device, **session_options)
        except shotpaint.DeviceError as exc:
            FreeCAD.Console.PrintWarning(f"Shotpaint: {device}: {exc}; using the simulated device\n")
            self.session = document.start_haptics(obj, device="sim", **session_options)
        self.simulated = self.session.device_name == "simulated"
        self.target = None
        self.pressing = False
        self.report = None
        self._timer = QtCore.QTimer()
        self._timer.timeout.connect(self._frame)

    def start(self):
        super().start()
        if self.simulated:
            # The simulated hand starts at the workspace's centre, which is
            # inside the part, where the surface is not solid yet: it first
            # waits in front of the part, towards the viewer.
            points = self.picker.points  # the base mesh, as the paint tool's picker holds it
            centre = 0.5 * (points.min(axis=0) + points.max(axis=0))
            self.session.move_to(centre - self.painting_diagonal * self._into(), paint=False)
        self.session.start()
        self._timer.start(FRAME_MS)
        FreeCAD.Console.PrintMessage(f"Shotpaint: painting with the {self.session.device_name} "
                                     "stylus; Esc ends.\n")

    def stop(self, abandoned=False):
        self._timer.stop()
        if self.report is None and abandoned:
            try:  # forces to zero; the part is going, and what it was given with it
                self.report = document.abandon_haptics(self.obj, self.session)
            except Exception:
                self.report = self.session.stop()
        if self.report is None:
            self.report = document.stop_haptics(self.obj, self.session)
            r = self.report
            FreeCAD.Console.PrintMessage(
                f"Shotpaint: stylus stopped ({r.get('stop_reason', '')}): "
                f"{r.get('samples_painted', 0)} samples in {r.get('strokes', 0)} strokes, "
                f"{r.get('missed_deadlines', 0)} of {r.get('ticks', 0)} ticks late\n")
            if r.get("faulted"):
                FreeCAD.Console.PrintError(f"Shotpaint: the stylus stopped: {r.get('stop_reason')}\n")
        super().stop(abandoned=abandoned)

    # The mouse leads the simulated hand instead of painting itself.
    def _press(self, point):
        self.dragging = self.pressing = True
        self.target = np.asarray(point, dtype=float)

    def _paint_at(self, point):
        self.target = np.asarray(point, dtype=float)

    def _end_stroke(self):
        self.dragging = self.pressing = False

    def _into(self):
        """The unit view direction, into the screen."""
        into = np.array(tuple(self.view.getViewDirection()), dtype=float)
        return into / np.linalg.norm(into)

    def _frame(self):
        try:
            if self.simulated and self.target is not None:
                into = self._into()
                depth = 0.5 * self.radius if self.pressing else -2.0 * self.radius
                self.session.move_to(self.target + depth * into, paint=self.pressing)
            document.haptic_step(self.obj, self.session)
            state = self.session.state()
            self._show_cursor(tuple(state["tool"]))
            if not state["running"]:
                QtCore.QTimer.singleShot(0, gui_paint_tool.stop_active_tool)
        except Exception as exc:
            self._fail(exc)


def start_stylus(obj, device="sim", **session_options):
    """Start painting obj with a stylus (ends any tool already running).
    session_options go to shotpaint.HapticSession (e.g. watchdog_ms, zoom)."""
    gui_paint_tool.stop_active_tool()
    tool = StylusTool(obj, device=device, **session_options)
    tool.start()
    gui_paint_tool.set_active_tool(tool)
    return tool
