"""Reading meshes into numpy arrays."""

import os

from . import _shotpaint


def read_mesh(path):
    """Read STL (ASCII or binary), OBJ, PLY, OFF or 3MF.

    Returns ``(points, triangles)``: a float64 array of shape (n, 3) and a
    uint32 array of shape (m, 3). Raises :class:`shotpaint.ParseError` naming
    the line or byte of a malformed file, :class:`shotpaint.IoError` when it
    cannot be read, :class:`shotpaint.InvalidInputError` for an unknown
    extension.
    """
    return _shotpaint.read_mesh(os.fspath(path))
