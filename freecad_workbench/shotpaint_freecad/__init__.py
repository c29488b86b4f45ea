"""Shotpaint for FreeCAD: the document side of the workbench.

document   the painted part (a FeaturePython object) and the painting API
palette    its materials, kept in the document
results    boundary wires, split bodies and their export
storage    how the painting is kept inside the .FCStd
threemf    the paint read from a painted 3MF
importer   the 3MF import entry FreeCAD's File > Import calls
view_hook  where the GUI hands the document its view provider

The GUI modules load only when FreeCAD.GuiUp, and import only downward:
gui_common (icons, error reports) < gui_preferences, paint_overlay <
gui_paint_tool < gui_trim_tool, gui_stylus < gui_panels < gui_commands <
view_provider. Nothing of the document side imports a GUI module
(tests/freecad_workbench/test_import_layers.py checks both).
"""
