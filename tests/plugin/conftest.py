"""Shared fixtures for the Python module's tests (run with /usr/bin/python3 -m pytest).

The package is found through PYTHONPATH (ctest sets it to the build tree's
python folder); real meshes come from SHOTPAINT_MESH_DIR."""

import os

import numpy as np
import pytest

MESH_DIR = os.environ.get("SHOTPAINT_MESH_DIR", os.path.join(os.path.dirname(__file__), "../../../shared/data/meshes"))


def grid(n, size):
    """n x n squares of side size / n in the z = 0 plane, facing +z."""
    xs = np.linspace(0.0, size, n + 1)
    x, y = np.meshgrid(xs, xs)
    points = np.column_stack([x.ravel(), y.ravel(), np.zeros(x.size)])
    i, j = np.meshgrid(np.arange(n), np.arange(n))
    a = (j * (n + 1) + i).ravel()
    b, c, d = a + 1, a + n + 2, a + n + 1
    triangles = np.vstack([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    return points, triangles


@pytest.fixture
def bunny_path():
    path = os.path.join(MESH_DIR, "stanford-bunny.obj")
    if not os.path.exists(path):
        pytest.skip(f"no bunny at {path}")
    return path
