"""CAD parts: B-rep solids read from STEP/IGES/BRep files or handed over as
BRep text (what FreeCAD's ``Shape.exportBrepToString()`` gives), tessellated
for painting, and split into molding bodies."""

import os

import numpy as np

from . import _shotpaint
from .painting import Painting

SPLIT_MODES = _shotpaint.SPLIT_MODES  # ("skin", "cut")
CUT_SURFACES = _shotpaint.CUT_SURFACES  # ("auto", "sweep", "span")


class CadPart:
    """A B-rep part. Make one with :meth:`read` or :meth:`from_brep_text`."""

    def __init__(self, kernel):
        self._part = kernel
        self._tessellation = None

    @classmethod
    def read(cls, path):
        """Read .step/.stp, .iges/.igs or .brep/.brp (names and colours kept)."""
        return cls(_shotpaint.CadPart.read(os.fspath(path)))

    @classmethod
    def from_brep_text(cls, text):
        """A part from BRep text, e.g. FreeCAD's ``shape.exportBrepToString()``."""
        if not isinstance(text, str):
            raise _shotpaint.InvalidInputError(f"BRep text must be a str, got {type(text).__name__}")
        return cls(_shotpaint.CadPart.from_brep_text(text))

    def brep_text(self):
        """The part as BRep text (``Part.Shape().importBrepFromString`` reads it)."""
        return self._part.brep_text()

    @property
    def solid_count(self):
        return self._part.solid_count

    @property
    def face_count(self):
        return self._part.face_count

    @property
    def volume(self):
        return self._part.volume

    def check(self, what="part"):
        """Raise InvalidInputError unless the part is valid closed solids."""
        self._part.check(what)

    def tessellate(self, linear_deflection=0.0):
        """Mesh the part for painting (0: 0.1 % of its size). Returns a
        :class:`Painting` on that mesh, remembered for :meth:`split`."""
        if not linear_deflection >= 0.0:
            raise _shotpaint.InvalidInputError(
                f"linear_deflection must be >= 0, got {linear_deflection!r}")
        self._tessellation = _shotpaint.tessellate(self._part, float(linear_deflection))
        return Painting(self._tessellation.points, self._tessellation.triangles)

    @property
    def face_of(self):
        """Per triangle of the tessellation, the part's face it lies on."""
        self._require_tessellation()
        return self._tessellation.face_of

    def split(self, painting, materials=(), mode="skin", thickness=1.5, direction=None,
              on_step=None, surface="auto"):
        """Split the painted part into one body per shot.

        painting: the :class:`Painting` that :meth:`tessellate` returned.
        materials: dicts ``{"id", "name", "color": "#rrggbb"}`` over the
        defaults. mode: "skin" (a skin of ``thickness`` under each painted
        region) or "cut" (cut off along each boundary). surface, in cut mode:
        "sweep" (the boundary swept along ``direction`` or each region's mean
        normal), "span" (a plane or smooth patch across each loop of the
        borders: an end cut off, a band's slice) or "auto" (the sweep where
        it can cut, else the span; the steps say which). on_step(name) is called
        as each step starts; an exception it raises stops the split.
        Sharp painted corners are filtered first and the boundaries smoothed,
        as ``shotpaint split`` does; the painting itself is not changed. The
        painting must lie on this part (a tessellation of it).
        Returns a :class:`CadSplit`.
        """
        self._require_tessellation()
        result = _shotpaint.split_cad(self._part, self._tessellation, painting.kernel,
                                      list(materials), mode, float(thickness),
                                      _direction(direction), surface, on_step)
        return CadSplit(result)

    def _require_tessellation(self):
        if self._tessellation is None:
            raise _shotpaint.InvalidInputError("tessellate the part first (CadPart.tessellate)")


def _direction(direction):
    if direction is None:
        return []
    d = np.asarray(direction, dtype=np.float64).ravel()
    if d.shape != (3,):
        raise _shotpaint.InvalidInputError(f"direction must be three numbers, got {direction!r}")
    return [float(x) for x in d]


class CadSplit:
    """The bodies of a split CAD part and the checks on them."""

    def __init__(self, kernel):
        self._result = kernel

    def bodies(self):
        """Dicts: name, material_id, material, color, brep (BRep text of the solid)."""
        return self._result.bodies()

    def report(self):
        """bodies (name, material, volume, valid, closed), input_volume,
        volume_sum_error, overlap_volume, skin_thickness."""
        return self._result.report()

    def write_step(self, path):
        self._result.write_cad(os.fspath(path), "step")

    def write_iges(self, path):
        self._result.write_cad(os.fspath(path), "iges")

    def write_3mf(self, path, linear_deflection=0.0):
        self._result.write_meshes(os.fspath(path), "", float(linear_deflection))

    def write_stl(self, folder, linear_deflection=0.0):
        self._result.write_meshes("", os.fspath(folder), float(linear_deflection))


def split_mesh(painting, materials=(), mode="skin", thickness=1.5, direction=None,
               surface="auto"):
    """Split a painted closed mesh (a scan) into bodies with CGAL: sharp
    corners filtered, the boundaries smoothed and the regions repainted to
    them, as ``shotpaint split`` does with a mesh (the painting itself is not
    changed). Arguments as :meth:`CadPart.split`; on a mesh, ``surface="span"``
    closes each painted patch bordering only the substrate along one loop
    with a faired surface across that loop. Returns a :class:`MeshSplit`."""
    return MeshSplit(_shotpaint.split_mesh(painting.kernel, list(materials), mode,
                                           float(thickness), _direction(direction), surface))


class MeshSplit:
    """The bodies of a split mesh: triangle meshes, written as 3MF or STL."""

    def __init__(self, kernel):
        self._result = kernel

    def bodies(self):
        """Dicts: name, material_id, material, color, points, triangles."""
        return self._result.bodies()

    def report(self):
        return self._result.report()

    def write_3mf(self, path):
        self._result.write_3mf(os.fspath(path))

    def write_stl(self, folder):
        self._result.write_stl(os.fspath(folder))
