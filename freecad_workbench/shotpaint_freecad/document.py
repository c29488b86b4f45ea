"""The painted part: a FeaturePython document object holding a Shotpaint
painting, and the functions the GUI and scripts paint it through.

What the document keeps (storage.py): the base mesh and, for a CAD part, its
BRep text, written once; the painting's codes, written lazily (a stroke only
marks them stale; they are written when the document is saved, or by
flush()). The live shotpaint.Painting exists only in memory and is rebuilt
from those files when the document is reopened. Undo history does not
survive reopening.
"""

import os

import FreeCAD as App

import shotpaint

from . import palette, storage, view_hook

TYPE = "Shotpaint::PaintedPart"
CAD_EXTENSIONS = (".step", ".stp", ".iges", ".igs", ".brep", ".brp")
MESH_EXTENSIONS = (".stl", ".obj", ".ply", ".off", ".3mf")
TRANSACTION_PREFIX = "Shotpaint: "  # names the document's undo steps that are painting
LISTENER_KINDS = ("sample", "stroke", "undo", "redo", "restore", "replace")
RADIUS_OF_DIAGONAL = 0.02
DESCRIPTION = ("Shotpaint painted part: open it with the Shotpaint workbench installed to "
               "paint; its painting is kept in BaseMesh and PaintData")


class PaintedPartError(shotpaint.InvalidInputError):
    """An object or file that cannot become, or is not, a painted part."""


class PaintedPart:
    """The proxy of a painted part (an App::FeaturePython object)."""

    Type = TYPE

    def __init__(self, obj):
        self._start_runtime()
        obj.Proxy = self
        _add_properties(obj)

    def _start_runtime(self):
        self.painting = None      # the live shotpaint.Painting
        self.listeners = []
        self.codes_dirty = False  # PaintData is older than the painting
        self.cad = None           # shotpaint.CadPart with the painted tessellation
        self.last_split = None    # (CadSplit or MeshSplit, settings) of the last split
        self.load_error = ""
        self.revision = 0         # PaintRevision as the painting last left it
        self.step_names = set()   # the document's undo steps this part made
        self.steps_recorded = 0   # Painting.steps_made when the last step was recorded

    # FreeCAD 0.20.2 with Python 3.11 calls one pair or the other.
    def __getstate__(self):
        return {"Type": TYPE, "Format": storage.FORMAT_VERSION}

    def __setstate__(self, state):
        self._start_runtime()

    def dumps(self):
        return self.__getstate__()

    def loads(self, state):
        self.__setstate__(state)

    def execute(self, obj):
        pass

    def onChanged(self, obj, prop):
        """FreeCAD's undo and redo restore PaintRevision: the painting follows,
        one kernel step per revision (see _changed)."""
        if prop != "PaintRevision" or getattr(self, "painting", None) is None:
            return
        diff = obj.PaintRevision - self.revision
        if diff == 0:
            return  # our own change
        self.revision = obj.PaintRevision
        if diff < 0:
            take_back_unrecorded(obj)  # not in the document's history: it goes first
        step = self.painting.undo if diff < 0 else self.painting.redo
        done = sum(1 for _ in range(abs(diff)) if step())
        if done:
            self.codes_dirty = True
            _notify(obj, "undo" if diff < 0 else "redo")

    def onDocumentRestored(self, obj):
        self._start_runtime()
        try:
            base = storage.read_base(obj.BaseMesh)
            painting = shotpaint.Painting(base["points"], base["triangles"])
            codes = storage.read_codes(obj.PaintData, len(base["triangles"]))
            resampled = painting.from_codes(codes)
            if resampled:
                App.Console.PrintWarning(f"Shotpaint: {resampled} triangles of {obj.Label} were "
                                         "resampled while reading its painting\n")
            self.painting = painting
            self.revision = obj.PaintRevision
            self.steps_recorded = painting.steps_made
        except (shotpaint.Error, storage.StorageError, ValueError) as e:
            self.load_error = f"the painting of {obj.Label} could not be restored: {e}"
            App.Console.PrintError(f"Shotpaint: {self.load_error}\n")
        _attach_view_provider(obj)
        _notify(obj, "restore")


def add_cut_surface(obj):
    """The CutSurface property (auto, sweep, span), on parts made before it
    existed too."""
    if "CutSurface" in obj.PropertiesList:
        return
    obj.addProperty("App::PropertyEnumeration", "CutSurface", "Shotpaint",
                    "The cut's surface: sweep (the boundary swept along the direction), span "
                    "(a plane or smooth patch across each border loop: an end cut off), auto "
                    "(the sweep where it can cut, else the span)")
    obj.CutSurface = list(shotpaint.CUT_SURFACES)


def _add_properties(obj):
    group = "Shotpaint"
    obj.addProperty("App::PropertyLink", "Source", group, "The object the painting was made from")
    obj.addProperty("App::PropertyString", "SourceFile", group, "The file it was imported from")
    obj.addProperty("App::PropertyEnumeration", "SourceKind", group, "cad: a B-rep solid; mesh: a mesh")
    obj.SourceKind = ["cad", "mesh"]
    obj.addProperty("App::PropertyFileIncluded", "BaseMesh", group,
                    "The mesh the painting lives on (and the part's BRep)")
    obj.addProperty("App::PropertyFileIncluded", "PaintData", group, "The painting's codes")
    obj.addProperty("App::PropertyInteger", "PaintRevision", group,
                    "The painting's steps: on by each, back by each undo (FreeCAD's undo follows it)")
    obj.addProperty("App::PropertyLength", "Radius", group, "The brush's radius")
    palette.add_properties(obj)
    obj.addProperty("App::PropertyEnumeration", "SplitMode", group,
                    "skin: a skin under each painted region; cut: cut along the boundaries")
    obj.SplitMode = list(shotpaint.SPLIT_MODES)
    obj.addProperty("App::PropertyLength", "SkinThickness", group, "The skin's thickness")
    obj.addProperty("App::PropertyVector", "CutDirection", group,
                    "The cut's sweep direction; zero: each region's mean normal")
    add_cut_surface(obj)
    obj.addProperty("App::PropertyString", "SplitReport", group, "The last split's checks (JSON)")
    obj.addProperty("App::PropertyLink", "BoundaryGroup", group, "The boundary wires")
    obj.addProperty("App::PropertyLink", "BodyGroup", group, "The split bodies")
    obj.addProperty("App::PropertyLink", "RepaintGroup", group,
                    "The painting repainted to its smooth boundaries, a mesh per material")
    for name in ("SourceFile", "SourceKind", "BaseMesh", "PaintData", "SplitReport"):
        obj.setEditorMode(name, 1)
    for name in ("PaintRevision", "BoundaryGroup", "BodyGroup", "RepaintGroup"):
        obj.setEditorMode(name, 2)


def _attach_view_provider(obj):
    # The GUI hands over its view provider through view_hook (InitGui.py sets
    # it), so the document layer imports nothing from the GUI.
    factory = view_hook.view_provider_factory()
    if not App.GuiUp or obj.ViewObject is None or factory is None:
        return
    try:
        factory(obj.ViewObject)
    except Exception as e:  # the display must never stop the document from loading
        App.Console.PrintError(f"Shotpaint: cannot show {obj.Label}: {e}\n")


def is_painted_part(obj):
    return getattr(getattr(obj, "Proxy", None), "Type", None) == TYPE


def _proxy(obj):
    if not is_painted_part(obj):
        label = getattr(obj, "Label", repr(obj))
        raise PaintedPartError(f"{label} is not a Shotpaint painted part")
    return obj.Proxy


# ---- Making one -------------------------------------------------------------

def _shape_solids(source):
    import Part
    shape = getattr(source, "Shape", None)
    if not isinstance(shape, Part.Shape):
        return None
    if shape.isNull():
        raise PaintedPartError(f"{source.Label} has an empty shape: nothing to paint")
    solids = shape.Solids
    if not solids:
        raise PaintedPartError(f"{source.Label} holds no solid (its shape is a {shape.ShapeType}); "
                               "Shotpaint paints closed solids and meshes")
    return solids[0] if len(solids) == 1 else Part.makeCompound(solids)


def _mesh_arrays(mesh, label):
    import numpy as np
    if mesh.CountFacets == 0:
        raise PaintedPartError(f"{label} is an empty mesh: it has no triangles to paint")
    points, facets = mesh.Topology  # placement applied
    return (np.array([tuple(p) for p in points], dtype=np.float64),
            np.array(facets, dtype=np.uint32).reshape(-1, 3))


def create_painted_part(doc, source_obj):
    """A painted part made from a Part object holding solids, or a mesh object."""
    if source_obj is None:
        raise PaintedPartError("select a Part or Mesh object to paint")
    label = source_obj.Label
    if source_obj.isDerivedFrom("Mesh::Feature"):
        points, triangles = _mesh_arrays(source_obj.Mesh, label)
        obj = _new(doc, f"{label} painted", "mesh", shotpaint.Painting(points, triangles))
    else:
        shape = _shape_solids(source_obj)
        if shape is None:
            raise PaintedPartError(f"{label} ({source_obj.TypeId}) is neither a mesh nor a solid; "
                                   "select a Part or Mesh object")
        part = shotpaint.CadPart.from_brep_text(shape.exportBrepToString())
        obj = _new_cad(doc, f"{label} painted", part, label)
    obj.Source = source_obj
    if App.GuiUp and source_obj.ViewObject is not None:
        source_obj.ViewObject.Visibility = False
    return obj


def import_painted_part(doc, path):
    """A painted part read from a CAD file or a mesh file; a painted 3MF keeps its paint."""
    path = os.fspath(path)
    name, ext = os.path.splitext(os.path.basename(path))
    ext = ext.lower()
    if ext in CAD_EXTENSIONS:
        obj = _new_cad(doc, name, shotpaint.CadPart.read(path), os.path.basename(path))
    elif ext in MESH_EXTENSIONS:
        points, triangles = shotpaint.read_mesh(path)
        if len(triangles) == 0:
            raise PaintedPartError(f"{path} holds an empty mesh")
        painting = shotpaint.Painting(points, triangles)
        codes, materials = None, {}
        if ext == ".3mf":
            from . import threemf
            codes, materials, note = threemf.read_paint(path, len(triangles))
            if note:
                App.Console.PrintWarning(f"Shotpaint: {path}: {note}\n")
            if codes is not None:
                painting.from_codes(codes)
        obj = _new(doc, name, "mesh", painting)
        if codes is not None:
            areas = painting.material_areas()
            used = {i: m for i, m in materials.items() if i < len(areas) and areas[i] > 0}
            palette.from_3mf_materials(obj, used)
            _changed(obj, record=False)  # part of making the object
            flush(obj)
    else:
        raise PaintedPartError(f"{path}: Shotpaint imports {', '.join(CAD_EXTENSIONS + MESH_EXTENSIONS)}")
    obj.SourceFile = path
    return obj


def _new_cad(doc, label, part, what):
    part.check(what)
    painting = part.tessellate()
    obj = _new(doc, label, "cad", painting, part.brep_text(), part.face_of)
    obj.Proxy.cad = part
    return obj


def _new(doc, label, kind, painting, brep_text="", face_of=None):
    obj = doc.addObject("App::FeaturePython", "PaintedPart")
    proxy = PaintedPart(obj)
    obj.Label = label
    obj.Label2 = DESCRIPTION
    obj.SourceKind = kind
    base = storage.write_base(painting.base_points, painting.base_triangles, kind, brep_text, face_of)
    obj.BaseMesh = base
    storage.discard(base)
    proxy.painting = painting
    proxy.codes_dirty = True
    flush(obj)
    diagonal = painting.diagonal
    obj.Radius = RADIUS_OF_DIAGONAL * diagonal
    obj.SkinThickness = max(0.01 * diagonal, 1e-6)
    _attach_view_provider(obj)
    doc.recompute()
    return obj


# ---- The painting -------------------------------------------------------------

def painting_of(obj):
    """The live shotpaint.Painting of a painted part."""
    proxy = _proxy(obj)
    if proxy.painting is None:
        raise PaintedPartError(proxy.load_error or f"{obj.Label} has no painting")
    return proxy.painting


def cad_part_of(obj):
    """The shotpaint.CadPart of a CAD painted part, tessellated exactly as the
    painting's mesh (what CadPart.split needs)."""
    proxy = _proxy(obj)
    if obj.SourceKind != "cad":
        raise PaintedPartError(f"{obj.Label} is a mesh, not a CAD part")
    if proxy.cad is None:
        import numpy as np
        base = storage.read_base(obj.BaseMesh)
        part = shotpaint.CadPart.from_brep_text(base["brep"])
        again = part.tessellate()
        if not (np.array_equal(again.base_points, base["points"])
                and np.array_equal(again.base_triangles, base["triangles"])):
            raise PaintedPartError(
                f"the part of {obj.Label} now tessellates differently from the mesh it was painted "
                "on (another OpenCASCADE?), so it cannot be split; paint a new painted part")
        proxy.cad = part
    return proxy.cad


def flush(obj):
    """Writes the painting's codes to PaintData if they are stale; True if written."""
    proxy = _proxy(obj)
    if proxy.painting is None or not proxy.codes_dirty:
        return False
    path = storage.write_codes(proxy.painting.to_codes())
    try:
        target = _own_paint_file(obj)
        if target:
            # The property's own copy is rewritten in place: assigning a new
            # file fails while FreeCAD is saving (slotStartSaveDocument).
            storage.replace_file(path, target)
        else:
            obj.PaintData = path
    finally:
        storage.discard(path)
    proxy.codes_dirty = False
    return True


def _own_paint_file(obj):
    """The document's copy of PaintData. During "Save As" FreeCAD has already
    moved it to the new transient folder while the property still names the
    old one, so look there too."""
    current = obj.PaintData
    if not current:
        return ""
    for candidate in (current, os.path.join(obj.Document.TransientDir, os.path.basename(current))):
        if os.path.isfile(candidate):
            return candidate
    return ""


def materials_of(obj):
    _proxy(obj)
    return palette.materials_of(obj)


def set_material(obj, id, name=None, color=None):  # noqa: A002 (the shared API's name)
    _proxy(obj)
    return palette.set_material(obj, id, name=name, color=color)


def add_listener(obj, callback):
    """callback(obj, kind) after each change, kind one of LISTENER_KINDS."""
    _proxy(obj).listeners.append(callback)


def remove_listener(obj, callback):
    listeners = _proxy(obj).listeners
    if callback in listeners:
        listeners.remove(callback)


def _notify(obj, kind):
    for callback in list(obj.Proxy.listeners):
        try:
            callback(obj, kind)
        except Exception as e:  # one broken listener must not stop painting
            App.Console.PrintError(f"Shotpaint: a {kind} listener failed: {e}\n")


def _move_revision(obj, delta):
    """PaintRevision on (or back) by delta, as this part's own change (onChanged
    leaves it alone)."""
    proxy = obj.Proxy
    proxy.revision = obj.PaintRevision + delta
    obj.PaintRevision = proxy.revision
    obj.purgeTouched()


def _changed(obj, what="stroke", record=True):
    """Marks the painting changed (codes stale) and records the kernel steps
    made since the last record (Painting.steps_made). Where the document keeps
    an undo history they go into it as one step, "Shotpaint: <what> (<label>)",
    which moves PaintRevision on by their number: FreeCAD's Edit > Undo and
    Redo then reach the painting through PaintedPart.onChanged, in order with
    the document's other changes. Work that made no kernel step records
    nothing."""
    proxy = obj.Proxy
    painting = proxy.painting
    steps = painting.steps_made - proxy.steps_recorded
    proxy.steps_recorded = painting.steps_made
    if steps > 0 or not record:
        proxy.codes_dirty = True
    if steps <= 0 or not record:
        return
    doc = obj.Document
    own = bool(doc.UndoMode) and not doc.HasPendingTransaction and not doc.Transacting
    if own:
        name = f"{TRANSACTION_PREFIX}{what} ({obj.Label})"
        proxy.step_names.add(name)  # the label may change; the step keeps its name
        doc.openTransaction(name)
    _move_revision(obj, steps)
    if own:
        doc.commitTransaction()


def begin_stroke(obj):
    painting_of(obj).begin_stroke()


def add_sample(obj, point, radius, material):
    result = painting_of(obj).add_sample(point, radius, material)
    _notify(obj, "sample")
    return result


def end_stroke(obj):
    changed = painting_of(obj).end_stroke()
    _changed(obj, "stroke")
    _notify(obj, "stroke")
    return changed


def paint(obj, points, radius, material):
    """One whole stroke through points; the kernel's result dict."""
    result = painting_of(obj).paint(points, radius, material)
    _changed(obj, "stroke")
    _notify(obj, "stroke")
    return result


def _next_step(obj, kind):
    """Where undo (or redo) of obj's painting goes now: "document" (FreeCAD's
    history, whose next step is this part's painting), "kernel" (no document
    history to keep in step with: it is off, or has no step left while the
    painting has) or None (nothing to do). Raises PaintedPartError when the
    document's next step is something else: taking the painting's would make
    the two histories part ways."""
    doc = obj.Document
    names = (doc.UndoNames if kind == "undo" else doc.RedoNames) if doc.UndoMode else []
    if names:
        if names[0] in obj.Proxy.step_names:
            return "document"
        raise PaintedPartError(f"the document's next step to {kind} is \"{names[0]}\", not "
                               f"painting on {obj.Label}: use Edit > {kind.capitalize()}")
    painting = painting_of(obj)
    return "kernel" if (painting.undo_count if kind == "undo" else painting.redo_count) else None


def can_step(obj, kind):
    """Whether undo(obj) (kind "undo") or redo(obj) would take a painting step now."""
    try:
        return _next_step(obj, kind) is not None
    except PaintedPartError:
        return False


def _history(obj, kind):
    where = _next_step(obj, kind)
    if where == "document":
        before = obj.PaintRevision
        doc = obj.Document
        doc.undo() if kind == "undo" else doc.redo()
        return obj.PaintRevision != before
    if where is None:
        return False
    painting = painting_of(obj)
    done = painting.undo() if kind == "undo" else painting.redo()
    if done:
        obj.Proxy.codes_dirty = True
        # Back a step on undo, on one on redo, as the document's history would
        # put it: a history that resumes later (FreeCAD's, past its limit)
        # finds the revision it recorded.
        _move_revision(obj, -1 if kind == "undo" else 1)
        _notify(obj, kind)
    return done


def undo(obj):
    return _history(obj, "undo")


def redo(obj):
    return _history(obj, "redo")


def filter_corners(obj, threshold_degrees=135.0):
    """The kernel's sharp-corner filter (one undo step)."""
    result = painting_of(obj).filter_corners(threshold_degrees)
    _changed(obj, "corner filter")
    if result["changed"]:
        _notify(obj, "replace")
    return result


def trim(obj, start, end, line, region, edge_length=0.0):
    """Moves the stretch of region's boundary between start and end onto the
    drawn line (Painting.trim; one undo step). Returns the kernel's dict."""
    result = painting_of(obj).trim(start, end, line, region, edge_length)
    _changed(obj, "trim")
    _notify(obj, "stroke")
    return result


def take_back_unrecorded(obj):
    """Close the painting's open stroke and take back for good every kernel
    step not recorded in the document's history (a stroke an undo interrupts,
    or the work of a tool whose part is going)."""
    proxy = obj.Proxy
    painting = getattr(proxy, "painting", None)
    if painting is None:
        return
    if painting.kernel.stroke_open:
        painting.end_stroke()
    for _ in range(painting.steps_made - proxy.steps_recorded):
        painting.undo()
    proxy.steps_recorded = painting.steps_made


class _SaveObserver:
    """Writes stale codes just before a document is saved."""

    def slotStartSaveDocument(self, doc, filename):
        for obj in doc.Objects:
            if is_painted_part(obj):
                try:
                    flush(obj)
                except Exception as e:
                    App.Console.PrintError(f"Shotpaint: could not store the painting of "
                                           f"{obj.Label}: {e}\n")


_save_observer = _SaveObserver()
App.addDocumentObserver(_save_observer)


# -- painting with a stylus ------------------------------------------------------
def start_haptics(obj, device="sim", **options):
    """A shotpaint.HapticSession on obj's painting (not started), painting with
    the part's radius and active material unless options say otherwise."""
    painting = painting_of(obj)
    options.setdefault("radius", float(getattr(obj.Radius, "Value", obj.Radius)))
    options.setdefault("material", max(1, int(obj.ActiveMaterial)))
    return shotpaint.HapticSession(painting, device=device, **options)


def haptic_step(obj, session):
    """Paint what the session's stylus touched since the last call (call it
    about 30 times a second); returns the samples painted."""
    painted = session.paint_step()
    if painted:
        obj.Proxy.codes_dirty = True
        _notify(obj, "sample")
    # Each finished stroke is a step of the document's history at once, so
    # that an undo in the middle of the session finds the two in step.
    _changed(obj, "stylus stroke")
    return painted


def stop_haptics(obj, session):
    """Stop the session's loops; returns its report."""
    report = session.stop()
    _changed(obj, "stylus stroke")  # the last one, closed by the stop
    _notify(obj, "stroke")
    return report


def abandon_haptics(obj, session):
    """Stop the session of a part that is going: what it painted since the
    last recorded step is taken back, not recorded. Returns the report."""
    report = session.stop()
    take_back_unrecorded(obj)
    return report
