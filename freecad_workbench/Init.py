# Shotpaint's console start-up: FreeCAD runs this file with exec at launch,
# with or without the GUI (so no __file__, and nothing that needs Qt here).
import FreeCAD

# `freecadcmd -t TestShotpaint` finds the headless tests under this name
# (the test module itself comes from PYTHONPATH or an install --with-tests).
FreeCAD.__unit_test__ += ["TestShotpaint"]

# File > Import of a 3MF through Shotpaint keeps its PrusaSlicer paint; other
# formats are better imported by FreeCAD itself and then painted.
FreeCAD.addImportType("Shotpaint painted part (*.3mf)", "shotpaint_freecad.importer")


def _shotpaint_check_install():
    # Said once at start-up (without loading anything), so a missing piece is
    # named before a document holding painted parts fails to load.
    import importlib.util
    for module, what in (("shotpaint", "the kernel module"),
                         ("shotpaint_freecad", "the workbench package")):
        if importlib.util.find_spec(module) is None:
            FreeCAD.Console.PrintError(
                "Shotpaint: " + what + " '" + module + "' is not installed; painted parts "
                "will open without their painting (run scripts/install_workbench.sh)\n")


_shotpaint_check_install()
