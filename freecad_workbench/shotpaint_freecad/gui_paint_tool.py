"""The sphere paint tool in the 3D view: press and drag on the part to paint.

Mouse moves and buttons arrive through addEventCallbackPivy. A press on the
painted part starts a stroke and swallows the event (so the view does not
rotate); a press anywhere else is left to the navigation style. Ctrl+wheel
changes the radius and a button release ends the stroke through a Qt event
filter on the view's GL widget (Coin gets no wheel event of its own in 0.20,
and a release whose press we took must not reach FreeCAD's selection). Esc ends
the tool. Other visible objects of the document in front of the part hide it
from the tool, as they do from the eye.

A stylus paints through gui_stylus.StylusTool, which keeps this tool's
picking and cursor and lets a haptic session do the painting.
"""

import time

import numpy as np
import FreeCAD
import FreeCADGui as Gui
from pivy import coin
from PySide2 import QtCore, QtWidgets

from . import document, palette

WHEEL_STEP = 1.1          # radius factor per wheel notch
OCCLUSION_SLACK = 5e-3    # of the diagonal: an object nearer than the part by less hides nothing
OCCLUSION_DEFLECTION = 2e-3  # of the diagonal: how finely other shapes are meshed for it
RADIUS_LIMITS = (0.001, 0.5)  # fraction of the part's diagonal

_active = None


def active_tool():
    return _active


def set_active_tool(tool):
    """Make `tool` (started) the one Esc and stop_active_tool() end."""
    global _active
    _active = tool


def stop_active_tool(abandoned=False):
    """End the active tool; `abandoned`: its part is going, so an unfinished
    step is dropped instead of recorded in the document."""
    global _active
    if _active is not None:
        tool, _active = _active, None
        tool.stop(abandoned=abandoned)


def _shown(obj):
    """Whether obj is drawn: visible, and so is every App::Part holding it."""
    if obj.ViewObject is None or not obj.ViewObject.Visibility:
        return False
    return all(p.ViewObject is None or p.ViewObject.Visibility
               for p in obj.InListRecursive if p.isDerivedFrom("App::Part"))


class _DocumentWatch:
    """Ends the tool (and closes its panel) when its painted part is deleted or
    its document closed, before anything can reach what is gone."""

    def _end_if(self, gone):
        tool = _active
        if tool is None:
            return
        try:
            hit = gone(tool.obj)
        except Exception:  # the object is half gone already
            hit = True
        if hit:
            if Gui.Control.activeDialog():
                Gui.Control.closeDialog()
            stop_active_tool(abandoned=True)

    def slotDeletedObject(self, obj):
        self._end_if(lambda mine: mine is obj or mine.Name == obj.Name and mine.Document is obj.Document)

    def slotDeletedDocument(self, doc):
        self._end_if(lambda mine: mine.Document is doc or mine.Document.Name == doc.Name)


_watch = _DocumentWatch()
FreeCAD.addDocumentObserver(_watch)


def gl_widget(view=None):
    """The QOpenGLWidget of the active 3D view (None if there is none)."""
    main = Gui.getMainWindow()
    area = main.findChild(QtWidgets.QMdiArea)
    sub = area.activeSubWindow() if area is not None else None
    if sub is not None:
        widget = sub.findChild(QtWidgets.QOpenGLWidget)
        if widget is not None:
            return widget
    candidates = [w for w in main.findChildren(QtWidgets.QOpenGLWidget) if w.isVisible()]
    return candidates[0] if candidates else None


class _ViewFilter(QtCore.QObject):
    """Qt-side input the Coin callbacks do not get reliably: Ctrl+wheel, and
    the button release ending a stroke (the navigation style may keep it).
    Ctrl+Z, Ctrl+Shift+Z and Ctrl+Y are FreeCAD's Edit > Undo and Redo, which
    reach the painting through the document's history; while the tool is busy
    (a stroke or a stylus session on) they are held back, so a step never
    goes while it is being made."""

    def __init__(self, tool):
        super().__init__()
        self.tool = tool

    @staticmethod
    def _history_key(event):
        """"undo", "redo" or None for a key event."""
        mods = event.modifiers() & (QtCore.Qt.ControlModifier | QtCore.Qt.ShiftModifier)
        if event.key() == QtCore.Qt.Key_Z and mods == QtCore.Qt.ControlModifier:
            return "undo"
        if (event.key() == QtCore.Qt.Key_Z and mods == (QtCore.Qt.ControlModifier | QtCore.Qt.ShiftModifier)) \
                or (event.key() == QtCore.Qt.Key_Y and mods == QtCore.Qt.ControlModifier):
            return "redo"
        return None

    def eventFilter(self, watched, event):
        kind = event.type()
        if kind in (QtCore.QEvent.ShortcutOverride, QtCore.QEvent.KeyPress) and \
                self._history_key(event) is not None and self.tool.busy:
            event.accept()  # the key comes to us, not to FreeCAD's undo, and does nothing
            return True
        if kind == QtCore.QEvent.Wheel and event.modifiers() & QtCore.Qt.ControlModifier:
            notches = event.angleDelta().y() / 120.0
            self.tool.set_radius(self.tool.radius * WHEEL_STEP ** notches)
            return True
        if kind == QtCore.QEvent.MouseButtonRelease and event.button() == QtCore.Qt.LeftButton \
                and self.tool.dragging:
            try:
                self.tool._end_stroke()
            except Exception as exc:
                self.tool._fail(exc)
            return True  # the press was ours too: FreeCAD must not take it for a click
        return False


class ParallelRayPicker:
    """Ray picking on the base mesh for rays of one direction (an orthographic
    camera): the triangles, projected on the view plane, are bucketed in a 2D
    grid built once per view direction, so a pick tests a few dozen triangles
    instead of every face Coin's pick action would test."""

    def __init__(self, points, triangles):
        self.points = np.asarray(points, dtype=np.float64)
        self.triangles = np.asarray(triangles, dtype=np.int64)
        self.direction = None

    def _prepare(self, d):
        self.direction = d
        helper = np.array([1.0, 0.0, 0.0]) if abs(d[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
        u = np.cross(d, helper)
        u /= np.linalg.norm(u)
        self.axes = np.stack((u, np.cross(d, u)))
        tri2 = (self.points @ self.axes.T)[self.triangles]  # (m, 3, 2)
        lo, hi = tri2.min(axis=1), tri2.max(axis=1)
        self.cell = max(float(np.median((hi - lo).max(axis=1))) * 2.0, 1e-12)
        self.origin = lo.min(axis=0)
        i0 = np.floor((lo - self.origin) / self.cell).astype(np.int64)
        i1 = np.floor((hi - self.origin) / self.cell).astype(np.int64)
        self.rows = int(i1[:, 1].max()) + 1
        span = i1 - i0 + 1
        count = span[:, 0] * span[:, 1]
        owner = np.repeat(np.arange(len(count)), count)
        k = np.arange(len(owner)) - np.repeat(np.cumsum(count) - count, count)
        ix = i0[owner, 0] + k % span[owner, 0]
        iy = i0[owner, 1] + k // span[owner, 0]
        cell_id = ix * self.rows + iy
        order = np.argsort(cell_id, kind="stable")
        self.cell_ids, self.cell_tris = cell_id[order], owner[order]

    def pick(self, origin, direction):
        """(point, triangle) of the nearest hit along the ray, or None."""
        d = np.asarray(direction, dtype=np.float64)
        d = d / np.linalg.norm(d)
        if self.direction is None or np.dot(d, self.direction) < 1.0 - 1e-12:
            self._prepare(d)
        o = np.asarray(origin, dtype=np.float64)
        ix, iy = np.floor((self.axes @ o - self.origin) / self.cell).astype(np.int64)
        if ix < 0 or iy < 0 or iy >= self.rows:
            return None
        key = ix * self.rows + iy
        a, b = np.searchsorted(self.cell_ids, [key, key + 1])
        tris = self.cell_tris[a:b]
        if len(tris) == 0:
            return None
        p0, p1, p2 = (self.points[self.triangles[tris, i]] for i in range(3))
        e1, e2 = p1 - p0, p2 - p0  # Moller-Trumbore, all candidates at once
        pv = np.cross(d, e2)
        det = np.einsum("ij,ij->i", e1, pv)
        ok = np.abs(det) > 1e-30
        inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
        tv = o - p0
        u = np.einsum("ij,ij->i", tv, pv) * inv
        qv = np.cross(tv, e1)
        v = (qv @ d) * inv
        t = np.einsum("ij,ij->i", e2, qv) * inv
        hit = ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 0)
        if not hit.any():
            return None
        best = np.argmin(np.where(hit, t, np.inf))
        return tuple(o + t[best] * d), int(tris[best])


class PaintTool:
    """One painting session on one painted part in the active 3D view."""

    action = "painting"  # for messages
    greeting = "drag on the part to paint, Ctrl+wheel changes the radius, Esc ends."

    def __init__(self, obj, eraser=False, on_radius=None):
        self.obj = obj
        self.eraser = eraser
        self.on_radius = on_radius  # the panel's callback to show a new radius
        self.view = Gui.ActiveDocument.ActiveView
        self.vp = obj.ViewObject.Proxy
        painting = document.painting_of(obj)
        self.painting_diagonal = painting.diagonal
        self.picker = ParallelRayPicker(painting.base_points, painting.base_triangles)
        self._occluders = (None, None)  # (what they were built from, a picker or None)
        self.verify_pick = None  # a list: each pick also done by Coin, for tests
        self.event_sent_at = None  # perf_counter() of a test's synthetic event
        self.radius = float(getattr(obj.Radius, "Value", obj.Radius))
        self.dragging = False
        self.timings = []    # per sample: pick_ms, paint_ms (kernel + overlay)
        self.samples = []    # the painted points, part coordinates
        self._callbacks = []
        self._filter = None

    # -- life cycle -------------------------------------------------------
    def start(self):
        self.refresh_occluders()
        for event_type, handler in ((coin.SoLocation2Event, self._on_move),
                                    (coin.SoMouseButtonEvent, self._on_button),
                                    (coin.SoKeyboardEvent, self._on_key)):
            cb = self.view.addEventCallbackPivy(event_type.getClassTypeId(), handler)
            self._callbacks.append((event_type, cb))
        # FreeCAD's preselection picks the whole scene on every mouse move;
        # the tool shows its own cursor instead, so it is off while we paint.
        self._highlight = None
        try:
            field = self.view.getSceneGraph().getField("highlightMode")
            if field is not None:
                self._highlight = (field, field.getValue())
                field.setValue(2)  # SoFCUnifiedSelection::OFF
        except Exception:
            self._highlight = None
        widget = gl_widget(self.view)
        if widget is not None:
            self._filter = _ViewFilter(self)
            widget.installEventFilter(self._filter)
            self._widget = widget
        FreeCAD.Console.PrintMessage(f"Shotpaint: {self.greeting}\n")

    def stop(self, abandoned=False):
        if self.dragging:
            if abandoned:
                self._drop_stroke()
            else:
                self._end_stroke()
        for event_type, cb in self._callbacks:
            try:
                self.view.removeEventCallbackPivy(event_type.getClassTypeId(), cb)
            except Exception:
                pass  # the view may already be closed
        self._callbacks = []
        if self._filter is not None:
            try:
                self._widget.removeEventFilter(self._filter)
            except RuntimeError:
                pass
            self._filter = None
        if self._highlight is not None:
            field, value = self._highlight
            try:
                field.setValue(value)
            except Exception:
                pass
            self._highlight = None
        try:
            self.vp.cursor.hide()
        except Exception:
            pass  # the view provider may be gone with its part

    # -- settings -----------------------------------------------------------
    @property
    def busy(self):
        """True while a step is being made (undo must wait)."""
        return self.dragging

    @property
    def material(self):
        return 0 if self.eraser else int(self.obj.ActiveMaterial)

    def set_radius(self, radius):
        lo, hi = (f * self.painting_diagonal for f in RADIUS_LIMITS)
        self.radius = min(max(float(radius), lo), hi)
        if self.on_radius is not None:
            self.on_radius(self.radius)

    # -- picking ------------------------------------------------------------
    def _pick(self, event_cb):
        """The point of the painted part under the cursor (part coordinates), or None."""
        camera = self.view.getCameraNode()
        if camera.getTypeId() == coin.SoOrthographicCamera.getClassTypeId():
            point = self._pick_parallel(event_cb, camera)
            if self.verify_pick is not None:
                coin_point = self._pick_coin(event_cb)
                self.verify_pick.append((point, coin_point))
            return point
        return self._pick_coin(event_cb)

    def _pick_parallel(self, event_cb, camera):
        region = event_cb.getAction().getViewportRegion()
        pos = event_cb.getEvent().getNormalizedPosition(region)
        volume = camera.getViewVolume(region.getViewportAspectRatio())
        near, far = (np.array(p.getValue()) for p in volume.projectPointToLine(pos))
        # The ray starts on the near plane: what lies before it is not shown.
        hit = self.picker.pick(near, far - near)
        if hit is None:
            return None
        occluders = self._occluders[1]
        if occluders is not None:
            blocker = occluders.pick(near, far - near)
            # Surfaces on the part's own (its source mesh, repainted meshes, skin
            # bodies) do not hide it; anything clearly nearer does.
            if blocker is not None and np.linalg.norm(np.subtract(blocker[0], near)) < \
                    np.linalg.norm(np.subtract(hit[0], near)) - OCCLUSION_SLACK * self.painting_diagonal:
                return None
        return hit[0]

    def refresh_occluders(self):
        """What else the view shows, as triangles the ray tests against: the
        document's visible Part and Mesh objects other than this part and its
        source. Rebuilt only when they changed (called at the start and on each
        press). An object that cannot be meshed is left out, with a warning."""
        try:
            self._build_occluders()
        except Exception as exc:
            FreeCAD.Console.PrintWarning(f"Shotpaint: objects in front of {self.obj.Label} "
                                         f"cannot be taken into account: {exc}\n")

    def _build_occluders(self):
        source = getattr(self.obj, "Source", None)
        own = {self.obj.Name} | ({source.Name} if source is not None else set())
        for prop in ("BoundaryGroup", "RepaintGroup", "BodyGroup"):  # results lying on the part
            group = getattr(self.obj, prop, None)
            if group is not None:
                own.update(o.Name for o in group.Group)
        items = []
        for o in self.obj.Document.Objects:
            if o.Name in own or not _shown(o):
                continue
            if o.isDerivedFrom("Mesh::Feature") and o.Mesh.CountFacets:
                items.append((o, "mesh"))
            elif o.isDerivedFrom("Part::Feature") and not o.Shape.isNull() and o.Shape.Faces:
                items.append((o, "shape"))
        key = tuple((o.Name, kind, o.getGlobalPlacement().toMatrix().A,
                     o.Mesh.CountFacets if kind == "mesh" else o.Shape.hashCode())
                    for o, kind in items)
        if key == self._occluders[0]:
            return
        points, triangles, offset = [], [], 0
        for o, kind in items:
            if kind == "mesh":
                p, t = o.Mesh.Topology  # with the object's own placement
            else:
                p, t = o.Shape.tessellate(OCCLUSION_DEFLECTION * self.painting_diagonal)
            if not t:
                continue
            # A container's placement (an App::Part's) moves what it holds too.
            outer = o.getGlobalPlacement().multiply(o.Placement.inverse())
            points.append(np.array([tuple(outer.multVec(v)) for v in p], dtype=np.float64))
            triangles.append(np.asarray(t, dtype=np.int64) + offset)
            offset += len(p)
        picker = ParallelRayPicker(np.vstack(points), np.vstack(triangles)) if points else None
        self._occluders = (key, picker)

    def _pick_coin(self, event_cb):
        """Coin's own pick (every face of the scene: slow on big meshes)."""
        picked = event_cb.getPickedPoint()
        if picked is None or not self.vp.overlay.picked_faces_node(picked.getPath()):
            return None
        return tuple(picked.getObjectPoint().getValue())  # the face set's own space

    def _show_cursor(self, point):
        if point is None:
            self.vp.cursor.hide()
            return
        rgb = palette.color_table(self.obj)[self.material]
        self.vp.cursor.show(point, self.radius, rgb)

    # -- event handlers ---------------------------------------------------
    def _on_move(self, event_cb):
        try:
            t0 = time.perf_counter()
            point = self._pick(event_cb)
            t1 = time.perf_counter()
            self._show_cursor(point)
            if self.dragging:
                event_cb.setHandled()
                if point is not None:
                    self._paint_at(point)
                    self.timings.append({"pick_ms": (t1 - t0) * 1e3,
                                         "paint_ms": (time.perf_counter() - t1) * 1e3,
                                         "enter_s": t0 - (self.event_sent_at or t0),
                                         "done_at": time.perf_counter()})
        except Exception as exc:
            self._fail(exc)

    def _on_button(self, event_cb):
        try:
            event = event_cb.getEvent()
            if event.getButton() != coin.SoMouseButtonEvent.BUTTON1:
                return
            if event.getState() == coin.SoButtonEvent.DOWN:
                self.refresh_occluders()
                point = self._pick(event_cb)
                if point is None:
                    return  # not on the part: let the view navigate
                event_cb.setHandled()
                self._press(point)
            elif self.dragging:
                event_cb.setHandled()
                self._end_stroke()
        except Exception as exc:
            self.dragging = False
            self._fail(exc)

    def _on_key(self, event_cb):
        event = event_cb.getEvent()
        if event.getKey() == coin.SoKeyboardEvent.ESCAPE and \
                event.getState() == coin.SoButtonEvent.DOWN:
            event_cb.setHandled()
            # Removing callbacks from inside one is unsafe: leave the callback first.
            QtCore.QTimer.singleShot(0, self._escape)

    # -- painting -----------------------------------------------------------
    def _press(self, point):
        """The button went down on the part at `point`: a stroke starts."""
        self.dragging = True
        document.begin_stroke(self.obj)
        self._paint_at(point)

    def _paint_at(self, point):
        document.add_sample(self.obj, point, self.radius, self.material)
        self.samples.append(point)

    def _end_stroke(self):
        self.dragging = False
        document.end_stroke(self.obj)

    def _drop_stroke(self):
        """Take the open stroke back for good (its part is going)."""
        self.dragging = False
        try:
            document.take_back_unrecorded(self.obj)
        except Exception:
            pass

    def _escape(self):
        """Esc: the tool ends, and its panel closes."""
        _close_from_escape()

    def _fail(self, exc):
        FreeCAD.Console.PrintError(f"Shotpaint: {self.action} failed: {exc}\n")


def _close_from_escape():
    if Gui.Control.activeDialog():
        Gui.Control.closeDialog()
    stop_active_tool()


def start_tool(obj, eraser=False, on_radius=None):
    """Start painting `obj` in the active view (ends any tool already running)."""
    global _active
    stop_active_tool()
    tool = PaintTool(obj, eraser=eraser, on_radius=on_radius)
    tool.start()
    _active = tool
    return tool
