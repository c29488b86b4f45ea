"""The paint in a 3MF file: PrusaSlicer's per-triangle mmu_segmentation codes
and the core spec's base materials.

shotpaint.read_mesh gives the geometry; this module reads only what the mesh
reader leaves out, so it trusts the triangle order to match, which holds for a
file with one mesh object (what Shotpaint and PrusaSlicer write for one part).
"""

import xml.etree.ElementTree as ElementTree
import zipfile

SLIC3R_NS = "http://schemas.slic3r.org/3mf/2017/06"
CORE_NS = "http://schemas.microsoft.com/3dmanufacturing/core/2015/02"
_PAINT = f"{{{SLIC3R_NS}}}mmu_segmentation"
_RELS_NS = "http://schemas.openxmlformats.org/package/2006/relationships"


def _model_entry(archive):
    """The start part named by _rels/.rels, else the usual name."""
    try:
        rels = ElementTree.fromstring(archive.read("_rels/.rels"))
        for rel in rels.iter(f"{{{_RELS_NS}}}Relationship"):
            if rel.get("Type", "").endswith("/3dmodel"):
                return rel.get("Target", "").lstrip("/")
    except (KeyError, ElementTree.ParseError):
        pass
    return "3D/3dmodel.model"


def read_paint(path, triangle_count):
    """Returns (codes, materials, note): codes a list of strings (one per
    triangle) or None when the file has no paint Shotpaint can place;
    materials {id: (name, "#rrggbb")} from the first base materials group;
    note says why the paint was left out ("" when it was not)."""
    try:
        with zipfile.ZipFile(path) as archive:
            root = ElementTree.fromstring(archive.read(_model_entry(archive)))
    except (OSError, KeyError, zipfile.BadZipFile, ElementTree.ParseError) as e:
        return None, {}, f"its paint could not be read ({e})"

    materials = {}
    group = root.find(f"{{{CORE_NS}}}resources/{{{CORE_NS}}}basematerials")
    if group is not None:
        for i, base in enumerate(group.findall(f"{{{CORE_NS}}}base")):
            materials[i] = (base.get("name", ""), base.get("displaycolor", ""))

    meshes = root.findall(f"{{{CORE_NS}}}resources/{{{CORE_NS}}}object/{{{CORE_NS}}}mesh")
    triangles = [t for m in meshes for t in m.iter(f"{{{CORE_NS}}}triangle")]
    codes = [t.get(_PAINT, "") for t in triangles]
    if not any(codes):
        return None, materials, ""
    if len(meshes) != 1 or len(codes) != triangle_count:
        return None, materials, (f"its paint is on {len(meshes)} mesh objects and "
                                 f"{len(codes)} triangles against {triangle_count} read; "
                                 "Shotpaint keeps paint from one-object files only")
    return codes, materials, ""
