"""A painting on a triangle mesh: strokes, undo/redo, and saving it as text."""

import numbers

import numpy as np

from . import _shotpaint

# The kernel's material ids are 0..MATERIAL_COUNT - 1 (0 is the base:
# painting with it erases). A painting is saved (to_codes, a 3MF) in
# PrusaSlicer's encoding, which carries ids 0..MATERIALS_IN_3MF - 1: those are
# the ones a Painting paints with.
MATERIAL_COUNT = _shotpaint.MATERIAL_COUNT
MATERIALS_IN_3MF = _shotpaint.MATERIALS_IN_3MF


def default_materials():
    """The kernel's MATERIAL_COUNT materials before any are named: a list of
    dicts ``{"id", "name", "color": "#rrggbb"}`` ("Base", "Paint 1", ...)."""
    return _shotpaint.default_materials()


def _material(material):
    if isinstance(material, bool) or not isinstance(material, numbers.Integral):
        raise _shotpaint.InvalidInputError(f"material must be an integer, got {material!r}")
    if not 0 <= material < MATERIALS_IN_3MF:
        raise _shotpaint.InvalidInputError(
            f"material {material} is outside 0..{MATERIALS_IN_3MF - 1} (0 erases)")
    return int(material)


def _points(points):
    a = np.asarray(points, dtype=np.float64)
    if a.ndim == 1 and a.shape == (3,):
        a = a.reshape(1, 3)
    return a


class Painting:
    """Paint on a mesh with a sphere tool (mesh-painting paper, sections 4-5).

    ``points`` is an (n, 3) array of vertex positions and ``triangles`` an
    (m, 3) array of vertex indices, outward-facing. The mesh itself never
    moves; painting refines it locally where the tool's edge passes, and
    :meth:`leaves` returns the refined triangles with their materials.

    Not thread-safe: call one painting from one thread at a time. Long
    calls release the GIL.
    """

    def __init__(self, points, triangles):
        self._mesh = _shotpaint.PaintedMesh(np.asarray(points, dtype=np.float64),
                                            np.asarray(triangles, dtype=np.int64))

    @property
    def kernel(self):
        """The extension object (for the other shotpaint functions)."""
        return self._mesh

    @property
    def base_points(self):
        return self._mesh.base_points

    @property
    def base_triangles(self):
        return self._mesh.base_triangles

    @property
    def diagonal(self):
        """The base mesh's bounding-box diagonal, model units."""
        return self._mesh.diagonal

    @property
    def leaf_count(self):
        """How many triangles the painted mesh has now."""
        return self._mesh.leaf_count

    @property
    def undo_count(self):
        return self._mesh.undo_count

    @property
    def redo_count(self):
        return self._mesh.redo_count

    @property
    def steps_made(self):
        """Undo steps ever made (strokes and edits that changed something); goes
        on counting past the history's 500, and undo takes nothing from it."""
        return self._mesh.steps_made

    def paint(self, points, radius, material):
        """Paint one stroke through ``points`` (an (k, 3) array, or one point).

        ``radius`` is the sphere tool's radius, one for all points or one per
        point; ``material`` 1..14 paints, 0 erases. Samples farther than half
        a radius from the surface do not touch it. The stroke is one undo
        step. Returns a dict: contact (any sample touched), leaves_added,
        leaves_changed, merges.
        """
        p = _points(points)
        r = np.atleast_1d(np.asarray(radius, dtype=np.float64))
        return self._mesh.paint_stroke(p, r, _material(material))

    def begin_stroke(self):
        """Start a stroke painted sample by sample (mouse or stylus)."""
        self._mesh.begin_stroke()

    def add_sample(self, point, radius, material):
        """Paint one sample of the open stroke. Returns a SampleResult."""
        x, y, z = (float(c) for c in point)
        return self._mesh.add_sample(x, y, z, float(radius), _material(material))

    def end_stroke(self):
        """Close the stroke; returns whether it changed anything (and so can be undone)."""
        return self._mesh.end_stroke()

    def undo(self):
        """Take back the last stroke or edit; False when there is none."""
        return self._mesh.undo()

    def redo(self):
        return self._mesh.redo()

    def leaves(self):
        """The painted mesh: a dict of arrays points (V, 3), triangles (T, 3),
        materials (T,) and base_of (T,), the base triangle each lies in."""
        return self._mesh.leaves()

    def track_changes(self, on=True):
        """Start (or stop) recording which base triangles change, for a display
        that redraws only those. Starting clears what was recorded."""
        self._mesh.track_changes(bool(on))

    def changed_triangles(self):
        """The base triangles whose leaves changed (painting, refining, merging,
        undo, redo) since the last call, ascending, as a uint32 array."""
        return self._mesh.take_changed_roots()

    def leaf_triangles(self, roots):
        """The leaves of the given base triangles as separate triangles: a dict
        of corners (k, 3, 3), materials (k,) and base_of (k,)."""
        return self._mesh.leaf_triangles(np.asarray(roots, dtype=np.int64).ravel())

    def material_areas(self):
        """Area per material id (array of 16), model units squared."""
        return self._mesh.material_areas()

    def filter_corners(self, threshold_degrees=135.0):
        """Remove painted leaves that stick out as sharp corners (one undo step,
        when it changed anything).

        Returns a dict: changed, reverted, filled, passes."""
        return self._mesh.filter_corners(float(threshold_degrees))

    def trim(self, start, end, line, region, edge_length=0.0):
        """Move a stretch of ``region``'s boundary onto a line drawn on the
        surface (the mesh-painting paper's semi-automatic trim, Fig. 9c).

        ``start`` and ``end`` are points near the same boundary curve of the
        region, where the stretch begins and ends; ``line`` is the new course,
        an (n, 3) array of points on the surface from ``start`` to ``end``.
        Where the line runs inside the region the region is trimmed, where it
        runs outside it is extended. ``edge_length`` is the size of the leaves
        made near the line (0: the median of the region's boundary leaves, the
        painting's own). One undo step. Returns a dict: changed, trimmed and
        extended (leaves given the other material or the region's),
        leaves_added, net_leaves, other (the material across the stretch),
        stretch_length (of the boundary replaced) and edge_length (used).
        Raises InvalidInputError, changing nothing, when there is no boundary
        to trim or the points or line are not on it or on the surface.
        """
        line = np.asarray(line, dtype=np.float64)
        if line.ndim != 2 or line.shape[1:] != (3,) or len(line) == 0:
            raise _shotpaint.InvalidInputError(
                f"line: give an (n, 3) array of points, got shape {line.shape}")
        return _shotpaint.trim_boundary(self._mesh, _points(start), _points(end), line,
                                        _material(region), float(edge_length))

    def to_codes(self):
        """The painting as one string per base triangle ("" where unpainted and
        unsplit), PrusaSlicer's mmu_segmentation encoding. :meth:`from_codes`
        on the same mesh rebuilds it exactly."""
        return self._mesh.encode_painting()

    def from_codes(self, codes):
        """Replace the painting by one saved with :meth:`to_codes` (clears undo).

        Returns how many triangles had to be resampled (0 for codes Shotpaint
        wrote). Raises ParseError naming the triangle of a malformed code."""
        codes = list(codes)
        for i, c in enumerate(codes):
            if not isinstance(c, str):
                raise _shotpaint.InvalidInputError(
                    f"codes: entry {i} is {type(c).__name__}, not a string")
        return self._mesh.decode_painting(codes)
