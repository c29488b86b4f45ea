"""Smooth boundary curves between painted regions."""

from dataclasses import dataclass

import numpy as np

from . import _shotpaint

_SIDES = ("left", "right", "unknown")


@dataclass
class Boundary:
    """One boundary curve, lying on the part.

    points: (n, 3) smooth curve (a closed curve does not repeat its start);
    traced: the staircase of leaf edges it was made from; left, right: the
    materials either side (left > right); length in model units;
    max_surface_distance: how far the curve strays from the surface.
    """
    points: np.ndarray
    traced: np.ndarray
    closed: bool
    left: int
    right: int
    length: float
    max_surface_distance: float
    on_staircase: bool
    edges_on_folds: int


def _kernel_and_side(painting, painted_side):
    if painted_side not in _SIDES:
        raise _shotpaint.InvalidInputError(
            f"painted_side must be one of {', '.join(_SIDES)}, got {painted_side!r}")
    return painting.kernel if hasattr(painting, "kernel") else painting


def _corner_angle(corner_angle_deg):
    if corner_angle_deg is None:
        return 0.0
    if not 0.0 < corner_angle_deg <= 180.0:
        raise _shotpaint.InvalidInputError(
            f"corner_angle_deg must lie in (0, 180], got {corner_angle_deg!r}")
    return float(corner_angle_deg)


def boundaries(painting, spacing=0.0, auto_spacing_edges=4.0, crease_angle_deg=45.0,
               painted_side="left", corner_angle_deg=None):
    """Trace the region boundaries of ``painting`` and smooth them.

    spacing: key-point spacing in model units (0: ``auto_spacing_edges``
    times each curve's mean traced edge). crease_angle_deg: where the
    boundary runs along a fold sharper than this it stays on the fold (180
    turns this off). painted_side: which side the brush painted ("left" for
    painting, "right" for erasing, "unknown" to follow the staircase).
    corner_angle_deg: filter painted corners sharper than this first, as
    ``shotpaint boundary`` does (135 there); None traces the painting as it
    is. The painting itself is not changed.
    Returns a list of :class:`Boundary`.
    """
    kernel = _kernel_and_side(painting, painted_side)
    curves = _shotpaint.smooth_boundaries(kernel, float(spacing), float(auto_spacing_edges),
                                          float(crease_angle_deg), painted_side,
                                          _corner_angle(corner_angle_deg))
    return [Boundary(**c) for c in curves]


def repaint(painting, spacing=0.0, auto_spacing_edges=4.0, crease_angle_deg=45.0,
            painted_side="left", corner_angle_deg=None):
    """The painted mesh cut along its smooth boundaries (:func:`boundaries`,
    same arguments), every piece in the material on its side: the regions
    end exactly on the curves instead of on the staircase of leaf edges.
    The painting itself is not changed.

    Returns a dict: points (V, 3), triangles (T, 3), materials (T,),
    base_of (T,) (the base triangle each piece lies in), cut_triangles (how
    many leaves the curves crossed) and curves (how many there were).
    Raises InvalidInputError when a curve cannot be followed across the mesh.
    """
    kernel = _kernel_and_side(painting, painted_side)
    return _shotpaint.repaint_to_curves(kernel, float(spacing), float(auto_spacing_edges),
                                        float(crease_angle_deg), painted_side,
                                        _corner_angle(corner_angle_deg))
