"""The material palette of a painted part, kept in the document.

A painting is kept in the document in the painted 3MF's encoding, so a
palette holds the materials that carries, shotpaint.MATERIALS_IN_3MF of them
(0..14): 0 is the base (painting with it erases), the rest are paints. A
painted part's palette lists the ones the designer uses, each with a name and
a "#rrggbb" colour, as JSON in the hidden string property ``Palette``;
``ActiveMaterial`` is the one the brush paints with.
"""

import json
import re

import numpy as np

import FreeCAD as App

import shotpaint

MATERIAL_COUNT = shotpaint.MATERIALS_IN_3MF

# The kernel's default colours, so a palette entry nobody renamed looks the
# same here as in the kernel's reports and files.
DEFAULT_COLORS = tuple(m["color"] for m in shotpaint.default_materials())[:MATERIAL_COUNT]

# A new painted part starts with the base and this many paints.
INITIAL_PAINTS = 4

_HEX = re.compile(r"^#[0-9a-fA-F]{6}$")


class PaletteError(ValueError):
    """A material id, name or colour that the palette cannot take."""


def default_material(material_id):
    name = "Base" if material_id == 0 else f"Paint {material_id}"
    return {"id": material_id, "name": name, "color": DEFAULT_COLORS[material_id]}


def default_palette():
    return [default_material(i) for i in range(INITIAL_PAINTS + 1)]


def _check_id(material_id):
    if isinstance(material_id, bool) or not isinstance(material_id, int):
        raise PaletteError(f"a material id is an integer 0..{MATERIAL_COUNT - 1}, "
                           f"got {material_id!r}")
    if not 0 <= material_id < MATERIAL_COUNT:
        raise PaletteError(f"material {material_id} is outside 0..{MATERIAL_COUNT - 1}")


def _check_color(color):
    if not isinstance(color, str) or not _HEX.match(color):
        raise PaletteError(f"a colour is written #rrggbb, got {color!r}")
    return color.lower()


def _check_name(name):
    if not isinstance(name, str) or not name.strip():
        raise PaletteError(f"a material name is a non-empty string, got {name!r}")
    return name.strip()


def add_properties(obj):
    obj.addProperty("App::PropertyString", "Palette", "Shotpaint",
                    "The materials in use, as JSON: id, name, #rrggbb colour")
    obj.addProperty("App::PropertyInteger", "ActiveMaterial", "Shotpaint",
                    "The material the brush paints with (0 erases)")
    obj.setEditorMode("Palette", 2)
    store(obj, default_palette())
    obj.ActiveMaterial = 1


def store(obj, entries):
    entries = sorted(entries, key=lambda e: e["id"])
    obj.Palette = json.dumps(entries)


def materials_of(obj):
    """[{"id", "name", "color"}] sorted by id; the base is always there."""
    try:
        entries = json.loads(obj.Palette) if obj.Palette else []
    except ValueError:
        App.Console.PrintWarning(f"Shotpaint: the palette of {obj.Label} is unreadable; "
                                 "using the default one\n")
        entries = []
    by_id = {}
    for e in entries:
        if isinstance(e, dict) and isinstance(e.get("id"), int) and 0 <= e["id"] < MATERIAL_COUNT:
            m = default_material(e["id"])
            m.update({k: e[k] for k in ("name", "color") if isinstance(e.get(k), str)})
            by_id[e["id"]] = m
    by_id.setdefault(0, default_material(0))
    return [by_id[k] for k in sorted(by_id)]


def material(obj, material_id):
    """The palette entry of one id (its default when the palette lacks it)."""
    _check_id(material_id)
    for m in materials_of(obj):
        if m["id"] == material_id:
            return m
    return default_material(material_id)


def set_material(obj, material_id, name=None, color=None):
    """Renames and/or recolours a material, adding it to the palette if it is
    not there yet. Returns the entry."""
    _check_id(material_id)
    entries = {m["id"]: m for m in materials_of(obj)}
    entry = entries.get(material_id, default_material(material_id))
    if name is not None:
        entry["name"] = _check_name(name)
    if color is not None:
        entry["color"] = _check_color(color)
    entries[material_id] = entry
    store(obj, list(entries.values()))
    return dict(entry)


def add_material(obj, name=None, color=None):
    """Adds the lowest unused paint id; PaletteError when all 14 are in use."""
    used = {m["id"] for m in materials_of(obj)}
    free = [i for i in range(1, MATERIAL_COUNT) if i not in used]
    if not free:
        raise PaletteError(f"all {MATERIAL_COUNT - 1} paints are in the palette already")
    return set_material(obj, free[0], name=name, color=color)


def set_active_material(obj, material_id):
    _check_id(material_id)
    if material_id not in {m["id"] for m in materials_of(obj)}:
        set_material(obj, material_id)
    obj.ActiveMaterial = material_id


def color_table(obj):
    """A (shotpaint.MATERIAL_COUNT, 3) float32 table of material colours, 0..1,
    from the object's palette (0.8 grey where it names none)."""
    table = np.full((shotpaint.MATERIAL_COUNT, 3), 0.8, dtype=np.float32)
    for entry in materials_of(obj):
        mid = int(entry["id"])
        if 0 <= mid < len(table):
            table[mid] = color_tuple(entry["color"])
    return table


def color_tuple(color):
    """"#rrggbb" -> (r, g, b) floats in 0..1, as FreeCAD's colour properties take."""
    c = _check_color(color)
    return tuple(int(c[i:i + 2], 16) / 255.0 for i in (1, 3, 5))


def from_3mf_materials(obj, materials):
    """Takes names and colours read from a painted 3MF: {id: (name, "#rrggbb")}."""
    entries = {m["id"]: m for m in materials_of(obj)}
    for material_id, (name, color) in materials.items():
        if not 0 <= material_id < MATERIAL_COUNT:
            continue
        entry = entries.get(material_id, default_material(material_id))
        if name and name.strip():
            entry["name"] = name.strip()
        if color and _HEX.match(color[:7]):
            entry["color"] = color[:7].lower()
        entries[material_id] = entry
    store(obj, list(entries.values()))
