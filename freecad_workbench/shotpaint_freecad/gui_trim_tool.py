"""Trimming a painted region in the 3D view (the mesh-painting paper's
semi-automatic trim, Fig. 9c).

Press on the region's boundary, drag the new course across the surface and
release on the same boundary: the stretch of boundary between the press and
the release moves onto the drawn line. Where the line runs inside the region
the region is trimmed, where it runs outside it is extended. The region is a
material chosen in the boundaries panel (the palette's active one to begin
with). Each trim is one undo step; Ctrl+Z, view navigation and Esc work as in
the paint tool, whose picking this tool shares.
"""

import numpy as np
import FreeCAD

from . import document, gui_paint_tool

CURSOR_FRACTION = 0.004  # the cursor's radius, of the part's diagonal
STEP_FRACTION = 0.002    # line points closer than this (of the diagonal) are dropped
LINE_RGB = (1.0, 0.85, 0.0)


class TrimError(document.PaintedPartError):
    """A trim that cannot be started as asked."""


class TrimTool(gui_paint_tool.PaintTool):
    action = "trimming"
    greeting = ("press on a boundary of the region, drag its new course and release on the "
                "same boundary; Esc ends.")

    def __init__(self, obj, region=None, on_result=None, on_error=None, on_stopped=None):
        super().__init__(obj)
        self.on_stopped = on_stopped  # called when Esc ends the tool
        self.region = int(obj.ActiveMaterial if region is None else region)
        self.on_result = on_result  # called with the kernel's dict after each trim
        self.on_error = on_error    # called with the exception when a trim is refused
        self.radius = CURSOR_FRACTION * self.painting_diagonal
        self.line = []
        self.results = []

    @property
    def material(self):
        return self.region

    def set_radius(self, radius):
        pass  # the cursor only marks the point: Ctrl+wheel does nothing here

    def _press(self, point):
        if self.region == 0:
            raise TrimError("choose the painted region to trim: the base material (0) "
                            "is not a region")
        self.dragging = True
        self.line = [np.asarray(point, dtype=float)]

    def _paint_at(self, point):
        # The line's last point follows the cursor (so the line ends where the
        # button is let go); a new point is kept once it is far enough on.
        p = np.asarray(point, dtype=float)
        if len(self.line) < 2 or np.linalg.norm(self.line[-2] - self.line[-1]) >= \
                STEP_FRACTION * self.painting_diagonal:
            self.line.append(p)
        else:
            self.line[-1] = p
        self.vp.line.show(self.line, LINE_RGB)
        self.samples.append(point)

    def _end_stroke(self):
        self.dragging = False
        line, self.line = self.line, []
        self.vp.line.hide()
        if len(line) < 2:
            FreeCAD.Console.PrintWarning("Shotpaint: drag from the boundary to the boundary to "
                                         "trim; a click does nothing\n")
            return
        result = document.trim(self.obj, line[0], line[-1], np.array(line), self.region)
        self.results.append(result)
        FreeCAD.Console.PrintMessage(
            f"Shotpaint: trimmed material {self.region} against {result['other']}: "
            f"{result['trimmed']} leaves trimmed, {result['extended']} extended, "
            f"{result['stretch_length']:.4g} of boundary replaced\n")
        if self.on_result is not None:
            self.on_result(result)

    def _escape(self):
        """Esc ends the trim only; the boundaries panel stays open."""
        if gui_paint_tool.active_tool() is self:
            gui_paint_tool.stop_active_tool()
        if self.on_stopped is not None:
            self.on_stopped()

    def _fail(self, exc):
        self.line = []
        self.vp.line.hide()
        super()._fail(exc)
        if self.on_error is not None:
            self.on_error(exc)

    def stop(self, abandoned=False):
        self.line = []
        self.dragging = False  # an unfinished drag is dropped, not applied
        super().stop(abandoned=abandoned)
        try:
            self.vp.line.hide()
        except Exception:
            pass  # the view provider may be gone with its part


def start_trim(obj, region=None, on_result=None, on_error=None, on_stopped=None):
    """Start the trim tool on obj (ends any tool already running)."""
    gui_paint_tool.stop_active_tool()
    tool = TrimTool(obj, region=region, on_result=on_result, on_error=on_error,
                    on_stopped=on_stopped)
    tool.start()
    gui_paint_tool.set_active_tool(tool)
    return tool
