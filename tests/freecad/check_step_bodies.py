"""Imports a STEP file into the real FreeCAD 0.20 and reports what arrived.

Run by FreeCAD, not by Python:
    freecadcmd check_step_bodies.py </dev/null          (no GUI: shapes only)
    xvfb-run -a freecad check_step_bodies.py            (GUI: colours as well)
FreeCAD gives a script no arguments of its own, so it takes them from the
environment:
    SHOTPAINT_STEP     the STEP file to import
    SHOTPAINT_RESULT   where to write the JSON report
    SHOTPAINT_MERGE    "1" or "0": FreeCAD's "Enable STEP Compound merge"
                       preference (ReadShapeCompoundMode); unset keeps
                       FreeCAD's default, which is on.
The report: {"gui": bool, "merge": bool, "objects": [...]}, one entry per
document object with a shape: its Label, TypeId, ShapeType, isValid(),
isClosed(), Volume, the volume of each solid it holds, and under the GUI its
ViewObject ShapeColor and the distinct DiffuseColor values. On failure:
{"error": traceback}. The process always ends, even under the GUI.
"""

import json
import os
import traceback

import FreeCAD

IMPORT_PREFERENCES = "User parameter:BaseApp/Preferences/Mod/Import"


def color(c):
    return [float(c[0]), float(c[1]), float(c[2])]


def describe(obj, gui):
    shape = obj.Shape
    entry = {
        "Label": obj.Label,
        "TypeId": obj.TypeId,
        "ShapeType": shape.ShapeType,
        "isValid": shape.isValid(),
        "isClosed": shape.isClosed(),
        "Volume": shape.Volume,
        "SolidVolumes": [s.Volume for s in shape.Solids],
    }
    view = obj.ViewObject if gui else None
    if view is not None and hasattr(view, "ShapeColor"):
        entry["ShapeColor"] = color(view.ShapeColor)
        entry["DiffuseColors"] = sorted({tuple(color(c)) for c in view.DiffuseColor})
    return entry


def import_step(path, gui):
    merge = os.environ.get("SHOTPAINT_MERGE")
    if merge is not None:
        FreeCAD.ParamGet(IMPORT_PREFERENCES + "/hSTEP").SetBool("ReadShapeCompoundMode", merge == "1")
    doc = FreeCAD.newDocument("ShotpaintStepCheck")
    if gui:
        import ImportGui

        ImportGui.insert(path, doc.Name)
    else:
        # Without the GUI, FreeCAD 0.20.2 crashes (SIGSEGV in Import.insert)
        # on any STEP with several top-level shapes, its own exports included,
        # when it groups them in an App::LinkGroup. Plain objects avoid that.
        FreeCAD.ParamGet(IMPORT_PREFERENCES).SetBool("UseLinkGroup", False)
        import Import

        Import.insert(path, doc.Name)
    doc.recompute()
    merged = FreeCAD.ParamGet(IMPORT_PREFERENCES + "/hSTEP").GetBool("ReadShapeCompoundMode", True)
    objects = [describe(o, gui) for o in doc.Objects if hasattr(o, "Shape") and o.TypeId != "App::LinkGroup"]
    return {"gui": gui, "merge": merged, "objects": objects}


def main():
    result_path = os.environ["SHOTPAINT_RESULT"]
    try:
        result = import_step(os.environ["SHOTPAINT_STEP"], bool(FreeCAD.GuiUp))
    except Exception:
        result = {"error": traceback.format_exc()}
    with open(result_path, "w") as out:
        json.dump(result, out, indent=1)


try:
    main()
finally:
    # Under the GUI the script runs inside the event loop, and the window
    # would stay open; freecadcmd would wait on its console.
    os._exit(0)
