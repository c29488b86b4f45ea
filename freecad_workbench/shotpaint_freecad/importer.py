"""File > Open / Import entry points for FreeCAD (registered in Init.py)."""

import os

import FreeCAD as App

from . import document


def open(filename):  # noqa: A001 (the name FreeCAD calls)
    """Opens a new document holding the painted part read from filename."""
    doc = App.newDocument(os.path.splitext(os.path.basename(filename))[0])
    return insert(filename, doc.Name)


def insert(filename, docname):
    """Adds the painted part read from filename to the document docname."""
    doc = App.getDocument(docname) if docname else App.ActiveDocument
    try:
        return document.import_painted_part(doc, filename)
    except Exception as e:
        App.Console.PrintError(f"Shotpaint: cannot import {filename}: {e}\n")
        return None
