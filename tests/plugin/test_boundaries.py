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


def boundary_vertices(mesh):
    """Vertices on edges whose two triangles have different materials."""
    t, m = mesh["triangles"], mesh["materials"]
    edges = np.vstack([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])
    owner = np.tile(np.arange(len(t)), 3)
    key = np.sort(edges, axis=1)
    order = np.lexsort((key[:, 1], key[:, 0]))
    key, owner = key[order], owner[order]
    same = np.all(key[1:] == key[:-1], axis=1)
    a, b = owner[:-1][same], owner[1:][same]
    differ = m[a] != m[b]
    return np.unique(key[:-1][same][differ].ravel())


def test_repainting_puts_the_region_edge_on_the_smooth_circle():
    points, triangles = grid(40, 2.0)
    painting = shotpaint.Painting(points, triangles)
    r = 0.3
    painting.paint([1.0, 1.0, 0.0], radius=r, material=4)
    codes = painting.to_codes()
    out = shotpaint.repaint(painting)
    assert out["curves"] == 1 and out["cut_triangles"] > 50
    assert set(np.unique(out["materials"])) == {0, 4}
    assert out["base_of"].max() < len(triangles)
    edge = 0.1 * r
    on_edge = out["points"][boundary_vertices(out)]
    assert len(on_edge) > 50
    radii = np.linalg.norm(on_edge[:, :2] - [1.0, 1.0], axis=1)
    assert np.abs(radii - r).max() < 0.25 * edge
    # The staircase itself strays farther: the smooth cut is not the leaves' edge.
    stair = painting.leaves()
    stair_radii = np.linalg.norm(stair["points"][boundary_vertices(stair)][:, :2] - [1.0, 1.0], axis=1)
    assert np.abs(stair_radii - r).max() > np.abs(radii - r).max()
    # Areas: the pieces cover the same plane, and the painting is untouched.
    tri = out["points"][out["triangles"]]
    areas = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    assert areas.sum() == pytest.approx(4.0, rel=1e-12)
    # The curve keeps within 0.25 d' inside the brush's circle, and so does the area.
    assert np.pi * (r - 0.25 * edge) ** 2 < areas[out["materials"] == 4].sum() < np.pi * r * r
    assert painting.to_codes() == codes


def test_repainting_an_unpainted_part_gives_its_mesh_back():
    points, triangles = grid(5, 1.0)
    out = shotpaint.repaint(shotpaint.Painting(points, triangles))
    assert (out["curves"], out["cut_triangles"], len(out["triangles"])) == (0, 0, 50)
    assert not out["materials"].any()


def test_the_corner_filter_is_asked_for_and_leaves_the_painting_alone():
    points, triangles = grid(12, 6.0)
    painting = shotpaint.Painting(points, triangles)
    # A thin stroke on a coarse grid: a staircase of sharp corners.
    painting.paint([[1.0, 1.3, 0.0], [5.0, 4.1, 0.0]], radius=0.6, material=2)
    codes, undo = painting.to_codes(), painting.undo_count
    plain = shotpaint.boundaries(painting)
    filtered = shotpaint.boundaries(painting, corner_angle_deg=135.0)
    assert len(plain) == len(filtered) == 1
    assert len(filtered[0].traced) < len(plain[0].traced)  # corners taken off the staircase
    assert painting.to_codes() == codes and painting.undo_count == undo
    smooth = shotpaint.repaint(painting, corner_angle_deg=135.0)
    assert smooth["curves"] == 1
    assert painting.to_codes() == codes
    for bad in (0.0, -5.0, 200.0, float("nan")):
        with pytest.raises(shotpaint.InvalidInputError, match="corner_angle_deg"):
            shotpaint.boundaries(painting, corner_angle_deg=bad)
