"""How a painted part looks in the 3D view: its leaves with one colour per
face (paint_overlay.PaintOverlay, updated per sample with only what changed;
rebuilt on undo, redo, restore and replace), the sphere cursor and the trim
tool's drawn line."""

import FreeCAD
from pivy import coin

from . import document, gui_commands, gui_paint_tool, palette
from .gui_common import icon_path
from .paint_overlay import PaintOverlay

CURSOR_TRANSPARENCY = 0.6


class SphereCursor:
    """A transparent sphere showing the tool where it would touch the surface."""

    def __init__(self):
        self.switch = coin.SoSwitch()
        sep = coin.SoSeparator()
        style = coin.SoPickStyle()
        style.style = coin.SoPickStyle.UNPICKABLE
        self.material = coin.SoMaterial()
        self.material.transparency = CURSOR_TRANSPARENCY
        self.translation = coin.SoTranslation()
        self.sphere = coin.SoSphere()
        for node in (style, self.material, self.translation, self.sphere):
            sep.addChild(node)
        self.switch.addChild(sep)
        self.hide()

    def show(self, point, radius, rgb):
        self.translation.translation.setValue(*[float(c) for c in point])
        self.sphere.radius = float(radius)
        self.material.diffuseColor.setValue(*[float(c) for c in rgb])
        self.switch.whichChild = coin.SO_SWITCH_ALL

    def hide(self):
        self.switch.whichChild = coin.SO_SWITCH_NONE


class LineMarker:
    """A polyline drawn on the surface (the trim tool's new course)."""

    WIDTH = 4.0

    def __init__(self):
        self.switch = coin.SoSwitch()
        sep = coin.SoSeparator()
        style = coin.SoPickStyle()
        style.style = coin.SoPickStyle.UNPICKABLE
        draw = coin.SoDrawStyle()
        draw.lineWidth = self.WIDTH
        # The line lies on the surface it was drawn on: without the depth
        # test the surface cannot hide half of it.
        depth = coin.SoDepthBuffer()
        depth.test = False
        self.color = coin.SoBaseColor()
        self.coords = coin.SoCoordinate3()
        self.lines = coin.SoLineSet()
        for node in (style, draw, depth, self.color, self.coords, self.lines):
            sep.addChild(node)
        self.switch.addChild(sep)
        self.hide()

    def show(self, points, rgb):
        points = [tuple(float(c) for c in p) for p in points]
        self.coords.point.setValues(0, len(points), points)
        self.coords.point.setNum(len(points))
        self.lines.numVertices.setValue(len(points))
        self.color.rgb.setValue(*[float(c) for c in rgb])
        self.switch.whichChild = coin.SO_SWITCH_ALL

    def hide(self):
        self.switch.whichChild = coin.SO_SWITCH_NONE


class ViewProviderPaintedPart:
    """View provider of a Shotpaint::PaintedPart: the painted overlay and the cursor."""

    def __init__(self, vobj):
        old = getattr(vobj, "Proxy", None)
        vobj.Proxy = self  # FreeCAD calls attach, unless the view object is attached already
        if not hasattr(self, "overlay") and getattr(old, "overlay", None) is not None:
            # Reopening: FreeCAD attached the proxy it restored, then the document
            # side made this one. Take over the restored proxy's nodes.
            self.__dict__.update({k: v for k, v in old.__dict__.items()})
            self._listen()

    def attach(self, vobj):
        self.ViewObject = vobj
        self.Object = vobj.Object
        self.overlay = PaintOverlay()
        self.cursor = SphereCursor()
        self.line = LineMarker()
        self.root = coin.SoSeparator()
        self.root.addChild(self.overlay.root)
        self.root.addChild(self.cursor.switch)
        self.root.addChild(self.line.switch)
        vobj.addDisplayMode(self.root, "Painted")
        self._tracking = None
        self._warned_full = False
        self._listen()
        self.refresh(quiet=True)  # on restore the painting may not be rebuilt yet

    def _listen(self):
        try:
            document.add_listener(self.Object, self._on_painting_event)
        except Exception as exc:  # never let a view problem stop the document loading
            FreeCAD.Console.PrintError(f"Shotpaint: cannot follow the painting of "
                                       f"{self.Object.Label}: {exc}\n")

    # -- FreeCAD view provider protocol -----------------------------------
    def getDisplayModes(self, vobj):
        return ["Painted"]

    def getDefaultDisplayMode(self):
        return "Painted"

    def setDisplayMode(self, mode):
        return mode

    def updateData(self, obj, prop):
        pass  # the painting's own events drive the display (see _on_painting_event)

    def onChanged(self, vobj, prop):
        pass

    def getIcon(self):
        return icon_path("Shotpaint.svg")

    def setEdit(self, vobj, mode=0):
        if mode != 0:
            return None
        gui_commands.start_paint_tool(vobj.Object)
        return True

    def unsetEdit(self, vobj, mode=0):
        gui_paint_tool.stop_active_tool()
        return True

    def doubleClicked(self, vobj):
        gui_commands.start_paint_tool(vobj.Object)
        return True

    def __getstate__(self):
        return None

    def __setstate__(self, state):
        return None

    def dumps(self):
        return None

    def loads(self, state):
        return None

    # -- display updates --------------------------------------------------
    def _painting(self):
        painting = document.painting_of(self.Object)
        if painting is not self._tracking and hasattr(painting, "track_changes"):
            painting.track_changes()
            self._tracking = painting
        return painting

    def refresh(self, quiet=False):
        """Rebuild the whole overlay from the painting (undo/redo/restore)."""
        try:
            painting = self._painting()
            if painting is None:
                return
            if hasattr(painting, "changed_triangles"):
                painting.changed_triangles()  # drop what the rebuild already shows
            self.overlay.rebuild(painting, palette.color_table(self.Object))
        except Exception as exc:
            if quiet:
                return
            FreeCAD.Console.PrintError(f"Shotpaint: cannot show the painting of "
                                       f"{self.Object.Label}: {exc}\n")

    def update_changed(self):
        """Rewrite only what the last samples changed."""
        painting = self._painting()
        if painting is not self.overlay.painting or not hasattr(painting, "changed_triangles"):
            if not self._warned_full:
                FreeCAD.Console.PrintWarning("Shotpaint: this shotpaint module cannot report "
                                             "changed triangles; redrawing the whole part.\n")
                self._warned_full = True
            self.refresh()
            return
        self.overlay.update(painting.changed_triangles())

    def recolor(self):
        try:
            self.overlay.recolor(palette.color_table(self.Object))
        except Exception as exc:
            FreeCAD.Console.PrintError(f"Shotpaint: cannot recolour {self.Object.Label}: {exc}\n")

    def _on_painting_event(self, obj, kind):
        try:
            if kind == "sample":
                self.update_changed()
            elif kind == "stroke":
                self.update_changed()
                if self.overlay.painting is not None and self.overlay.wasteful():
                    self.refresh()  # pack the runs between strokes, never during one
            elif kind == "palette":
                self.recolor()
            else:
                self.refresh()
        except Exception as exc:
            FreeCAD.Console.PrintError(f"Shotpaint: display update failed: {exc}\n")
