"""shotpaint.boundaries: smooth curves around painted regions."""

import numpy as np
import pytest

import shotpaint
from conftest import grid


def test_a_painted_disc_has_one_closed_circle_on_the_plane():
    points, triangles = grid(40, 2.0)
    painting = shotpaint.Painting(points, triangles)
    r = 0.3
    painting.paint([1.0, 1.0, 0.0], radius=r, material=4)
    curves = shotpaint.boundaries(painting)
    assert len(curves) == 1
    c = curves[0]
    assert c.closed and c.left == 4 and c.right == 0
    radii = np.linalg.norm(c.points[:, :2] - [1.0, 1.0], axis=1)
    edge = 0.1 * r  # the kernel's target edge length at the tool's edge
    assert np.abs(radii - r).max() < 0.25 * edge
    assert np.abs(c.points[:, 2]).max() < 1e-12
    assert c.length == pytest.approx(2 * np.pi * r, rel=0.01)
    assert len(c.traced) > 10


def test_an_unpainted_part_has_no_boundaries():
    points, triangles = grid(5, 1.0)
    assert shotpaint.boundaries(shotpaint.Painting(points, triangles)) == []


def test_bad_options_are_refused():
    points, triangles = grid(5, 1.0)
    painting = shotpaint.Painting(points, triangles)
    with pytest.raises(shotpaint.InvalidInputError, match="painted_side"):
        shotpaint.boundaries(painting, painted_side="outside")
    painting.paint([0.5, 0.5, 0.0], radius=0.2, material=1)
    with pytest.raises(shotpaint.InvalidInputError):
        shotpaint.boundaries(painting, spacing=-1.0)
