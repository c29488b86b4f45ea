# Shotpaint's GUI start-up: FreeCAD runs this file with exec (no __file__),
# so the icon path comes from the installed package, found on sys.path.


class ShotpaintWorkbench(Workbench):  # noqa: F821 (Workbench is FreeCAD's, in scope under exec)
    MenuText = "Shotpaint"
    ToolTip = "Paint material regions on parts and split them for multi-shot molding"

    def __init__(self):
        import importlib.util
        import os
        spec = importlib.util.find_spec("shotpaint_freecad")
        if spec is not None and spec.origin:
            folder = os.path.dirname(os.path.dirname(spec.origin))
            self.__class__.Icon = os.path.join(folder, "icons", "Shotpaint.svg")

    def Initialize(self):
        import FreeCAD
        try:
            from shotpaint_freecad import gui_commands, gui_preferences
        except Exception as exc:  # the kernel module is missing or broken
            FreeCAD.Console.PrintError(f"Shotpaint: the workbench cannot load: {exc}\n")
            return
        names = gui_commands.register()
        part_tools = ["Shotpaint_MakePaintedPart", "Shotpaint_Import"]
        paint_tools = ["Shotpaint_Paint", "Shotpaint_Eraser", "Shotpaint_Stylus", "Shotpaint_Undo",
                       "Shotpaint_Redo"]
        result_tools = ["Shotpaint_Boundaries", "Shotpaint_Split", "Shotpaint_Export"]
        assert set(part_tools + paint_tools + result_tools) == set(names)
        self.appendToolbar("Shotpaint", part_tools + paint_tools + result_tools)
        self.appendMenu("&Shotpaint", part_tools + ["Separator"] + paint_tools
                        + ["Separator"] + result_tools)
        gui_preferences.register()

    def Activated(self):
        pass

    def Deactivated(self):
        try:
            from shotpaint_freecad import gui_paint_tool
            gui_paint_tool.stop_active_tool()
        except Exception:
            pass

    def GetClassName(self):
        return "Gui::PythonWorkbench"


def _shotpaint_show_painted_parts():
    # The document layer (shotpaint_freecad.document) imports nothing from the
    # GUI; the GUI hands it the view provider here, at start-up, so painted
    # parts show even before the workbench is first chosen.
    def attach(view_object):
        from shotpaint_freecad import view_provider
        view_provider.ViewProviderPaintedPart(view_object)
    try:
        from shotpaint_freecad import view_hook
    except Exception:  # reported by Init.py's install check and by Initialize
        return
    view_hook.set_view_provider_factory(attach)


_shotpaint_show_painted_parts()
Gui.addWorkbench(ShotpaintWorkbench())  # noqa: F821
