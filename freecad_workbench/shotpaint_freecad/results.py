"""What a painted part gives the designer as FreeCAD objects: its boundary
curves as wires, the painting repainted to those curves as one mesh per
material, its split into one coloured, named body per shot, and those bodies
exported as STEP, IGES, 3MF or STL.

Results go into three groups per painted part (its BoundaryGroup,
RepaintGroup and BodyGroup); running again replaces what the group held.
"""

import json
import os
import shutil
import tempfile

import numpy as np
import FreeCAD as App

import shotpaint

from . import document, palette

SPLIT_MODES = shotpaint.SPLIT_MODES  # the kernel's names, in its order
CUT_SURFACES = shotpaint.CUT_SURFACES


class ResultError(shotpaint.InvalidInputError):
    """A result that cannot be made from this painted part as it is."""


def _group(obj, prop, title):
    """The painted part's group for one kind of result, emptied."""
    doc = obj.Document
    if prop not in obj.PropertiesList:  # a document saved before the property existed
        obj.addProperty("App::PropertyLink", prop, "Shotpaint", f"The {title}")
        obj.setEditorMode(prop, 2)
    group = getattr(obj, prop)
    if group is None or group.Document is not doc:
        group = doc.addObject("App::DocumentObjectGroup", prop)
        setattr(obj, prop, group)
    group.Label = f"{obj.Label} {title}"
    for child in list(group.Group):
        _remove_tree(doc, child)
    group.Group = []
    return group


def _remove_tree(doc, obj):
    for child in list(getattr(obj, "Group", []) or []):
        _remove_tree(doc, child)
    doc.removeObject(obj.Name)


# ---- Boundaries ---------------------------------------------------------------

def _curve_edge(points, closed, kind):
    import Part
    vectors = [App.Vector(*p) for p in points.tolist()]
    if kind == "bspline" and len(vectors) >= (3 if closed else 2):
        try:
            curve = Part.BSplineCurve()
            curve.interpolate(vectors, PeriodicFlag=closed)
            return curve.toShape()
        except Exception:  # OCCT refuses near-coincident points: fall back to the polyline
            pass
    return Part.makePolygon(vectors + vectors[:1] if closed else vectors)


def boundary_wires(obj, spacing=0.0, crease_angle_deg=45.0, kind="bspline"):
    """One Part::Feature wire per boundary curve of the painting, through its
    smooth points (kind "bspline": interpolated; "polyline": straight pieces).
    Returns the new objects, in the painted part's BoundaryGroup."""
    if kind not in ("bspline", "polyline"):
        raise ResultError(f"kind must be bspline or polyline, got {kind!r}")
    curves = shotpaint.boundaries(document.painting_of(obj), spacing=spacing,
                                  crease_angle_deg=crease_angle_deg)
    import Part
    group = _group(obj, "BoundaryGroup", "boundaries")
    names = {m["id"]: m["name"] for m in palette.materials_of(obj)}
    made = []
    for i, c in enumerate(curves):
        if len(c.points) < 2:
            continue
        wire = obj.Document.addObject("Part::Feature", "Boundary")
        wire.Shape = Part.Wire(_curve_edge(c.points, c.closed, kind))
        left = names.get(c.left, f"Paint {c.left}")
        right = names.get(c.right, f"Paint {c.right}")
        wire.Label = f"{obj.Label} boundary {i + 1} ({left} | {right})"
        for prop, value, tip in (("ShotpaintLeft", c.left, "Material on the left"),
                                 ("ShotpaintRight", c.right, "Material on the right")):
            wire.addProperty("App::PropertyInteger", prop, "Shotpaint", tip)
            setattr(wire, prop, int(value))
        group.addObject(wire)
        made.append(wire)
    obj.Document.recompute()
    App.Console.PrintMessage(f"Shotpaint: {len(made)} boundary curves on {obj.Label}\n")
    return made


# ---- Repainting ----------------------------------------------------------------

def repainted_meshes(obj, spacing=0.0, crease_angle_deg=45.0):
    """The painting repainted to its smooth boundary curves: the leaves cut
    along each curve, every piece in the material on its side, as one
    coloured Mesh::Feature per material whose edges are the curves (not the
    staircase of leaves). The painting itself is unchanged. Returns the new
    objects, in the painted part's RepaintGroup."""
    out = shotpaint.repaint(document.painting_of(obj), spacing=spacing,
                            crease_angle_deg=crease_angle_deg)
    group = _group(obj, "RepaintGroup", "smooth paint")
    names = {m["id"]: m["name"] for m in palette.materials_of(obj)}
    made = []
    for material in np.unique(out["materials"]).tolist():
        triangles = out["triangles"][out["materials"] == material]
        used, local = np.unique(triangles, return_inverse=True)
        feature = _mesh_feature(obj.Document, "SmoothPaint", out["points"][used],
                                local.reshape(-1, 3))
        feature.Label = f"{obj.Label} smooth {names.get(material, f'Paint {material}')}"
        _mark_material(obj, feature, material)
        group.addObject(feature)
        made.append(feature)
    obj.Document.recompute()
    App.Console.PrintMessage(f"Shotpaint: {obj.Label} repainted to {out['curves']} smooth curves "
                             f"({out['cut_triangles']} leaves cut) as {len(made)} meshes\n")
    return made


# ---- Split ----------------------------------------------------------------------

def _settings(obj, mode, thickness, direction, surface):
    # The names are checked where they are parsed, by the kernel's split.
    mode = obj.SplitMode if mode is None else mode
    if surface is None:
        surface = getattr(obj, "CutSurface", "auto")
    thickness = float(obj.SkinThickness.Value if thickness is None else thickness)
    if direction is None:
        d = obj.CutDirection
        direction = None if d.Length == 0 else (d.x, d.y, d.z)
    return mode, thickness, direction, surface


def _run_split(obj, mode, thickness, direction, surface, on_step):
    painting = document.painting_of(obj)
    materials = palette.materials_of(obj)
    if obj.SourceKind == "cad":
        # cad_part_of gives the part tessellated exactly as the painted mesh.
        part = document.cad_part_of(obj)
        result = part.split(painting, materials, mode, thickness, direction, on_step, surface)
    else:
        result = shotpaint.split_mesh(painting, materials, mode, thickness, direction, surface)
    obj.Proxy.last_split = (result, (mode, thickness, direction, surface))
    return result


def split(obj, mode=None, thickness=None, direction=None, on_step=None, surface=None):
    """Splits the painted part into one body per material: Part::Feature
    solids for a CAD part, Mesh::Feature meshes for a mesh. Settings left
    None come from the part's SplitMode, SkinThickness, CutDirection and
    CutSurface (and are stored back). The validity report lands in SplitReport (JSON) and the
    report view. Returns the body objects, in the part's BodyGroup."""
    mode, thickness, direction, surface = _settings(obj, mode, thickness, direction, surface)
    result = _run_split(obj, mode, thickness, direction, surface, on_step)
    obj.SplitMode = mode
    document.add_cut_surface(obj)
    obj.CutSurface = surface
    obj.SkinThickness = thickness
    if direction is not None:
        obj.CutDirection = App.Vector(*direction)
    report = result.report()
    obj.SplitReport = json.dumps(report, default=float)
    group = _group(obj, "BodyGroup", "bodies")
    made = [_add_body(obj, body) for body in result.bodies()]
    for body in made:
        group.addObject(body)
    obj.Document.recompute()
    App.Console.PrintMessage(report_text(obj, report))
    if not all(b.get("valid", True) and b.get("closed", True) for b in report["bodies"]):
        App.Console.PrintWarning(f"Shotpaint: some bodies of {obj.Label} failed the checks\n")
    return made


def _mesh_feature(doc, name, points, triangles):
    import Mesh
    feature = doc.addObject("Mesh::Feature", name)
    vectors = [App.Vector(*p) for p in np.asarray(points).tolist()]
    # Points must be Vectors: tuples crash FreeCAD 0.20.2's Mesh.Mesh.
    feature.Mesh = Mesh.Mesh((vectors, [tuple(t) for t in np.asarray(triangles).tolist()]))
    return feature


def _mark_material(obj, feature, material_id, color=None):
    """Tags a result with its material and shows it in the material's colour."""
    color = color or palette.material(obj, int(material_id))["color"]
    feature.addProperty("App::PropertyInteger", "ShotpaintMaterial", "Shotpaint", "Material id")
    feature.addProperty("App::PropertyString", "ShotpaintColor", "Shotpaint", "Colour, #rrggbb")
    feature.ShotpaintMaterial = int(material_id)
    feature.ShotpaintColor = color
    if App.GuiUp and feature.ViewObject is not None:
        rgb = palette.color_tuple(color)
        if hasattr(feature.ViewObject, "ShapeColor"):
            feature.ViewObject.ShapeColor = rgb
        elif hasattr(feature.ViewObject, "ShapeMaterial"):
            feature.ViewObject.ShapeMaterial.DiffuseColor = rgb


def _add_body(obj, body):
    doc = obj.Document
    if "brep" in body:
        import Part
        feature = doc.addObject("Part::Feature", "Body")
        shape = Part.Shape()
        shape.importBrepFromString(body["brep"])
        feature.Shape = shape
    else:
        feature = _mesh_feature(doc, "Body", body["points"], body["triangles"])
    feature.Label = f"{obj.Label} {body['name']}"
    _mark_material(obj, feature, body["material_id"], body.get("color"))
    return feature


def report_text(obj, report):
    """The split report as a few lines for the report view."""
    lines = [f"Shotpaint: {obj.Label} split into {len(report['bodies'])} bodies "
             f"(input volume {report['input_volume']:.6g})"]
    for b in report["bodies"]:
        state = "valid" if b.get("valid", True) else "INVALID"
        if not b.get("closed", True):
            state += ", NOT closed"
        lines.append(f"  {b['name']} ({b['material']}): volume {b['volume']:.6g}, {state}")
    lines.append(f"  volume sum error {report['volume_sum_error']:.3g}, overlap "
                 f"{report.get('overlap_volume', 0.0):.3g}")
    for s in report.get("skin_thickness", []):
        lines.append(f"  skin of material {s['material']}: thickness {s['min']:.4g}.."
                     f"{s['max']:.4g} (median {s['median']:.4g}, {s['samples']} samples)")
    return "\n".join(lines) + "\n"


# ---- Export ----------------------------------------------------------------------

def export_bodies(obj, path):
    """Writes the last split's bodies: .step/.stp or .iges/.igs (CAD parts),
    .3mf (all bodies in one file), .stl (one file per body, named
    <stem>_<body>.stl beside path) or an existing folder (STL files in it).
    Without a split in memory (e.g. after reopening) the split is run again
    with the stored settings. Returns the paths written."""
    path = os.fspath(path)
    if obj.Proxy.last_split is None:
        App.Console.PrintMessage(f"Shotpaint: splitting {obj.Label} again for the export\n")
        _run_split(obj, *_settings(obj, None, None, None, None), None)
    result = obj.Proxy.last_split[0]
    ext = os.path.splitext(path)[1].lower()
    is_cad = isinstance(result, shotpaint.CadSplit)
    if ext in (".step", ".stp", ".iges", ".igs"):
        if not is_cad:
            raise ResultError(f"{obj.Label} is a mesh: its bodies export as 3MF or STL, not {ext}")
        (result.write_step if ext in (".step", ".stp") else result.write_iges)(path)
        return [path]
    if ext == ".3mf":
        result.write_3mf(path)
        return [path]
    if os.path.isdir(path):
        before = set(os.listdir(path))
        result.write_stl(path)
        return sorted(os.path.join(path, f) for f in set(os.listdir(path)) - before)
    if ext == ".stl":
        return _stl_beside(result, path)
    raise ResultError(f"{path}: bodies export as .step, .iges, .3mf, .stl or into a folder")


def _stl_beside(result, path):
    stem = os.path.splitext(path)[0]
    folder = tempfile.mkdtemp(prefix="shotpaint_stl_")
    try:
        result.write_stl(folder)
        written = []
        for name in sorted(os.listdir(folder)):
            target = f"{stem}_{name}"
            shutil.move(os.path.join(folder, name), target)
            written.append(target)
        return written
    finally:
        shutil.rmtree(folder, ignore_errors=True)
