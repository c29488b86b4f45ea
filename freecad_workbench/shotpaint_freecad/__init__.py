"""Shotpaint for FreeCAD: the document side of the workbench.

document   the painted part (a FeaturePython object) and the painting API
palette    its materials, kept in the document
results    boundary wires, split bodies and their export
storage    how the painting is kept inside the .FCStd
threemf    the paint read from a painted 3MF
importer   the 3MF import entry FreeCAD's File > Import calls

The GUI modules (view_provider, gui*) load only when FreeCAD.GuiUp.
"""
