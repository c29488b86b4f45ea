"""Shotpaint: paint material regions onto meshes and CAD parts.

The C++ kernel lives in the private extension ``_shotpaint``; this package
checks arguments, converts them to numpy arrays and documents the API.

    import numpy as np, shotpaint
    points, triangles = shotpaint.read_mesh("bunny.obj")
    painting = shotpaint.Painting(points, triangles)
    painting.paint([[0.0, 0.1, 0.02], [0.01, 0.1, 0.02]], radius=0.01, material=1)
    painting.undo()

Errors from the kernel arrive as :class:`Error` subclasses carrying the
kernel's message: :class:`InvalidInputError` and :class:`ParseError` are also
``ValueError``, :class:`IoError` is also ``OSError``.
"""

from ._shotpaint import DeviceError, Error, InvalidInputError, IoError, ParseError, TopologyError
from .meshes import read_mesh
from .painting import MATERIAL_COUNT, MATERIALS_IN_3MF, Painting, default_materials
from .boundaries import Boundary, boundaries, repaint
from .cad import CUT_SURFACES, SPLIT_MODES, CadPart, CadSplit, MeshSplit, split_mesh
from .haptics import HapticSession

__all__ = [
    "DeviceError", "Error", "InvalidInputError", "IoError", "ParseError", "TopologyError",
    "read_mesh", "Painting", "MATERIAL_COUNT", "MATERIALS_IN_3MF", "default_materials",
    "Boundary", "boundaries",
    "repaint", "CadPart", "CadSplit", "MeshSplit", "SPLIT_MODES", "CUT_SURFACES", "split_mesh", "HapticSession",
]
