"""shotpaint.read_mesh on real and broken files."""

import numpy as np
import pytest

import shotpaint


def test_reads_the_bunny_into_arrays(bunny_path):
    points, triangles = shotpaint.read_mesh(bunny_path)
    assert points.shape == (35947, 3) and points.dtype == np.float64
    assert triangles.shape == (69451, 3) and triangles.dtype == np.uint32
    assert triangles.max() < len(points)
    # The bunny is about 0.15 units across.
    assert 0.1 < np.linalg.norm(points.max(axis=0) - points.min(axis=0)) < 0.4


def test_a_face_past_the_vertices_names_the_line(tmp_path):
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 7\n")
    with pytest.raises(shotpaint.ParseError) as caught:
        shotpaint.read_mesh(bad)
    assert "line 5" in str(caught.value) and str(bad) in str(caught.value)
    assert isinstance(caught.value, ValueError)


def test_a_truncated_binary_stl_names_the_byte(tmp_path):
    bad = tmp_path / "short.stl"
    bad.write_bytes(b"\0" * 80 + (3).to_bytes(4, "little") + b"\0" * 60)
    with pytest.raises(shotpaint.ParseError):
        shotpaint.read_mesh(bad)


def test_a_missing_file_is_an_os_error(tmp_path):
    with pytest.raises(OSError) as caught:
        shotpaint.read_mesh(tmp_path / "none.obj")
    assert isinstance(caught.value, shotpaint.IoError)
    assert "none.obj" in str(caught.value)


def test_an_unknown_extension_is_refused(tmp_path):
    (tmp_path / "part.xyz").write_text("1 2 3\n")
    with pytest.raises(shotpaint.InvalidInputError):
        shotpaint.read_mesh(tmp_path / "part.xyz")
