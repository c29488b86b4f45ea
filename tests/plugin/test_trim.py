"""Painting.trim: a stretch of a region's boundary moved onto a drawn line."""

import numpy as np
import pytest

import shotpaint
from conftest import grid

R = 0.3          # the disc's radius, about (1, 1) on a 2 x 2 plane
EDGE = 0.1 * R   # the kernel's d' at the brush's edge
CUT = 1.2        # the chord x = CUT
HALF = np.sqrt(R * R - (CUT - 1.0) ** 2)


def disc(material=4):
    points, triangles = grid(40, 2.0)
    painting = shotpaint.Painting(points, triangles)
    painting.paint([1.0, 1.0, 0.0], radius=R, material=material)
    return painting


def chord(steps=20):
    ys = np.linspace(1.0 - HALF, 1.0 + HALF, steps)
    return np.column_stack([np.full(steps, CUT), ys, np.zeros(steps)])


def area_beyond(painting, material, x):
    """Area of ``material`` in leaves whose centroid lies at x > ``x``."""
    leaves = painting.leaves()
    tri = leaves["points"][leaves["triangles"]]
    centre = tri.mean(axis=1)
    areas = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    keep = (leaves["materials"] == material) & (centre[:, 0] > x)
    return areas[keep].sum()


def test_a_chord_inside_the_disc_trims_the_cap_off():
    painting = disc()
    before = painting.material_areas()[4]
    cap_before = area_beyond(painting, 4, CUT + EDGE)
    cap_painted = area_beyond(painting, 4, CUT)  # what lies past the chord, as painted
    assert cap_before > 0.005
    line = chord()
    result = painting.trim(line[0], line[-1], line, region=4)
    # A few leaves where the chord's ends meet the staircase may change the other way.
    assert result["changed"] and result["trimmed"] > 50
    assert result["extended"] < 0.05 * result["trimmed"]
    assert result["other"] == 0
    assert EDGE / np.sqrt(2) - 1e-12 <= result["edge_length"] <= EDGE + 1e-12
    # The arc it replaced, 2 R acos((CUT - 1) / R), as a staircase of leaf
    # edges: longer than the arc by up to 4 / pi where it runs diagonally.
    arc = 2 * R * np.arccos((CUT - 1.0) / R)
    assert 0.95 * arc < result["stretch_length"] < 4 / np.pi * arc
    assert area_beyond(painting, 4, CUT + EDGE) == 0.0
    assert area_beyond(painting, 4, CUT - EDGE) < area_beyond(painting, 4, 0.0)
    # What went is the cap past the chord, give or take half a leaf along the chord.
    removed = before - painting.material_areas()[4]
    assert removed == pytest.approx(cap_painted, abs=0.5 * EDGE * 2 * HALF)
    segment = R * R * np.arccos((CUT - 1.0) / R) - (CUT - 1.0) * HALF
    assert 0.5 * segment < removed < segment
    # One undo step: undo gives the disc back exactly, redo the trim.
    trimmed = painting.to_codes()
    assert painting.undo()
    assert painting.material_areas()[4] == pytest.approx(before, rel=1e-12)
    assert area_beyond(painting, 4, CUT + EDGE) == pytest.approx(cap_before, rel=1e-12)
    assert painting.redo()
    assert painting.to_codes() == trimmed


def test_a_line_outside_the_disc_extends_it():
    painting = disc()
    before = painting.material_areas()[4]
    x = 1.0 + R + 0.1
    ys = np.linspace(1.0 - 0.2, 1.0 + 0.2, 15)
    start = [1.0 + np.sqrt(R * R - 0.04), 0.8, 0.0]
    end = [1.0 + np.sqrt(R * R - 0.04), 1.2, 0.0]
    line = np.vstack([start, np.column_stack([np.full(15, x), ys, np.zeros(15)]), end])
    result = painting.trim(start, end, line, region=4)
    assert result["extended"] > 0 and result["trimmed"] == 0
    assert painting.material_areas()[4] > before + 0.01
    assert area_beyond(painting, 4, 1.0 + R + 0.05) > 0.0


def test_bad_trims_are_refused_and_change_nothing():
    painting = disc()
    codes, undo = painting.to_codes(), painting.undo_count
    line = chord()
    with pytest.raises(shotpaint.InvalidInputError, match="material 2 is nowhere"):
        painting.trim(line[0], line[-1], line, region=2)
    with pytest.raises(shotpaint.InvalidInputError):
        painting.trim([1.0, 1.0, 0.0], line[-1], line, region=4)  # the disc's centre
    with pytest.raises(shotpaint.InvalidInputError, match="line"):
        painting.trim(line[0], line[-1], np.zeros((0, 3)), region=4)
    with pytest.raises(shotpaint.InvalidInputError, match="start"):
        painting.trim([np.nan, 0.0, 0.0], line[-1], line, region=4)
    with pytest.raises(shotpaint.InvalidInputError, match="edge_length"):
        painting.trim(line[0], line[-1], line, region=4, edge_length=-1.0)
    with pytest.raises(shotpaint.InvalidInputError, match="material 15"):
        painting.trim(line[0], line[-1], line, region=15)
    assert painting.to_codes() == codes and painting.undo_count == undo
    points, triangles = grid(5, 1.0)
    with pytest.raises(shotpaint.InvalidInputError, match="nothing is painted"):
        shotpaint.Painting(points, triangles).trim([0, 0, 0], [1, 1, 0], [[0, 0, 0], [1, 1, 0]], 1)
