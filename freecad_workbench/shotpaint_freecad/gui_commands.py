"""The workbench's commands (toolbar buttons and menu entries).

Every Activated catches its errors and reports them as one sentence in the
report view: a command never takes FreeCAD down.
"""

import FreeCAD
import FreeCADGui as Gui

from . import document
from .gui_common import icon_path, report_error


def painted_parts(doc=None):
    doc = doc or FreeCAD.ActiveDocument
    return [o for o in doc.Objects if document.is_painted_part(o)] if doc else []


def current_part():
    """The painted part to act on: the selected one, else the only one in the document."""
    if FreeCAD.ActiveDocument is None:
        return None
    for obj in Gui.Selection.getSelection():
        if document.is_painted_part(obj):
            return obj
        for parent in obj.InList:  # a boundary wire or a body: its painted part
            if document.is_painted_part(parent):
                return parent
    parts = painted_parts()
    return parts[0] if len(parts) == 1 else None


def _apply_preferred_radius(obj):
    from . import gui_preferences
    obj.Radius = gui_preferences.radius_fraction() * document.painting_of(obj).diagonal


def make_painted_parts(sources):
    """Painted parts from the given objects; refused objects are reported, not raised."""
    made = []
    for src in sources:
        try:
            obj = document.create_painted_part(src.Document, src)
            _apply_preferred_radius(obj)
            if src.ViewObject is not None:
                src.ViewObject.Visibility = False
            made.append(obj)
        except Exception as exc:
            report_error(f"cannot make a painted part from {src.Label}", exc)
    if made:
        made[0].Document.recompute()
        Gui.SendMsgToActiveView("ViewFit")
    return made


def start_paint_tool(obj, eraser=False):
    """Open the paint panel on obj (which starts the sphere tool)."""
    from . import gui_panels
    gui_panels.show_panel(gui_panels.PaintPanel(obj, eraser=eraser))


class _Command:
    """Shared plumbing: resources from class attributes, errors reported."""
    icon = "Shotpaint.svg"
    menu = ""
    tip = ""
    needs_part = True

    def GetResources(self):
        return {"Pixmap": icon_path(self.icon), "MenuText": self.menu, "ToolTip": self.tip}

    def IsActive(self):
        if FreeCAD.ActiveDocument is None:
            return False
        return current_part() is not None if self.needs_part else True

    def Activated(self):
        try:
            self.run()
        except Exception as exc:
            report_error(f"{self.menu.replace('&', '').lower()} failed", exc)


class MakePaintedPart(_Command):
    icon, menu = "Shotpaint_MakePaintedPart.svg", "&Make painted part"
    tip = "Make a painted part from the selected solids or meshes"
    needs_part = False

    def IsActive(self):
        return FreeCAD.ActiveDocument is not None and bool(Gui.Selection.getSelection())

    def run(self):
        make_painted_parts(Gui.Selection.getSelection())


class ImportPart(_Command):
    icon, menu = "Shotpaint_Import.svg", "&Import part..."
    tip = "Import a STEP/IGES/BRep part or an STL/OBJ/PLY/OFF/3MF mesh as a painted part"
    needs_part = False

    def IsActive(self):
        return True

    def run(self):
        from PySide2 import QtWidgets
        path, _ = QtWidgets.QFileDialog.getOpenFileName(
            Gui.getMainWindow(), "Import a part to paint", "",
            "Parts and meshes (*.step *.stp *.iges *.igs *.brep *.brp *.stl *.obj *.ply *.off *.3mf)")
        if not path:
            return
        doc = FreeCAD.ActiveDocument or FreeCAD.newDocument()
        obj = document.import_painted_part(doc, path)
        _apply_preferred_radius(obj)
        doc.recompute()
        Gui.SendMsgToActiveView("ViewFit")


class PaintTool(_Command):
    icon, menu = "Shotpaint_Paint.svg", "&Paint"
    tip = "Paint with the sphere tool: drag on the part (Ctrl+wheel: radius, Esc: end)"

    def run(self):
        start_paint_tool(current_part())


class EraserTool(_Command):
    icon, menu = "Shotpaint_Eraser.svg", "&Erase"
    tip = "Erase paint back to the base material: drag on the part"

    def run(self):
        start_paint_tool(current_part(), eraser=True)


class StylusTool(_Command):
    icon, menu = "Shotpaint_Paint.svg", "Paint with a &stylus"
    tip = ("Paint with a haptic stylus (the simulated one, led by the mouse, when no device "
           "is plugged in): the surface pushes back, and paint goes where the stylus touches")

    def run(self):
        from . import gui_preferences, gui_stylus
        gui_stylus.start_stylus(current_part(), device=gui_preferences.haptic_device())


class UndoStroke(_Command):
    icon, menu = "Shotpaint_Undo.svg", "&Undo stroke"
    tip = "Take back the last stroke on the painted part"

    def IsActive(self):
        obj = current_part() if FreeCAD.ActiveDocument else None
        return obj is not None and _has_painting(obj) and document.can_step(obj, "undo")

    def run(self):
        document.undo(current_part())


class RedoStroke(_Command):
    icon, menu = "Shotpaint_Redo.svg", "&Redo stroke"
    tip = "Paint again the stroke last taken back"

    def IsActive(self):
        obj = current_part() if FreeCAD.ActiveDocument else None
        return obj is not None and _has_painting(obj) and document.can_step(obj, "redo")

    def run(self):
        document.redo(current_part())


class BoundariesPanel(_Command):
    icon, menu = "Shotpaint_Boundaries.svg", "&Boundaries..."
    tip = "Trace the smooth boundary curves between materials as wires"

    def run(self):
        from . import gui_panels
        gui_panels.show_panel(gui_panels.BoundariesPanel(current_part()))


class SplitPanel(_Command):
    icon, menu = "Shotpaint_Split.svg", "&Split..."
    tip = "Split the part into one body per material (skin or cut)"

    def run(self):
        from . import gui_panels
        gui_panels.show_panel(gui_panels.SplitPanel(current_part()))


class ExportBodies(_Command):
    icon, menu = "Shotpaint_Export.svg", "E&xport bodies..."
    tip = "Export the split bodies to STEP, 3MF or STL"

    def run(self):
        from . import gui_panels
        gui_panels.show_panel(gui_panels.ExportPanel(current_part()))


def _has_painting(obj):
    try:
        document.painting_of(obj)
        return True
    except Exception:
        return False


COMMANDS = {
    "Shotpaint_MakePaintedPart": MakePaintedPart,
    "Shotpaint_Import": ImportPart,
    "Shotpaint_Paint": PaintTool,
    "Shotpaint_Eraser": EraserTool,
    "Shotpaint_Stylus": StylusTool,
    "Shotpaint_Undo": UndoStroke,
    "Shotpaint_Redo": RedoStroke,
    "Shotpaint_Boundaries": BoundariesPanel,
    "Shotpaint_Split": SplitPanel,
    "Shotpaint_Export": ExportBodies,
}


def register():
    for name, cls in COMMANDS.items():
        Gui.addCommand(name, cls())
    return list(COMMANDS)
