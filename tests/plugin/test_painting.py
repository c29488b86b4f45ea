"""shotpaint.Painting: strokes, undo/redo, saving as codes, bad arguments."""

import math
import threading
import time

import numpy as np
import pytest

import shotpaint
from conftest import grid


def painted_area(painting, material):
    return float(painting.material_areas()[material])


def test_a_stroke_paints_the_capsule_it_sweeps():
    points, triangles = grid(40, 2.0)
    painting = shotpaint.Painting(points, triangles)
    r, length = 0.2, 0.8
    stroke = np.column_stack([np.linspace(0.6, 0.6 + length, 41), np.full(41, 1.0), np.zeros(41)])
    result = painting.paint(stroke, radius=r, material=3)
    assert result["contact"] and result["leaves_added"] > 0
    def capsule(radius):
        return 2 * radius * length + math.pi * radius * radius

    # A leaf is painted when all its corners are inside the tool, so the
    # region ends within one leaf (d' = R / 10 at the tool's edge) inside it.
    edge = 0.1 * r
    assert capsule(r - 0.75 * edge) < painted_area(painting, 3) < capsule(r)
    assert painted_area(painting, 0) + painted_area(painting, 3) == pytest.approx(4.0, rel=1e-12)


def test_samples_off_the_surface_paint_nothing():
    points, triangles = grid(10, 1.0)
    painting = shotpaint.Painting(points, triangles)
    result = painting.paint([0.5, 0.5, 0.3], radius=0.1, material=1)
    assert not result["contact"]
    assert painted_area(painting, 1) == 0.0
    assert painting.undo_count == 0


def test_undo_and_redo_give_back_each_state_exactly(bunny_path):
    points, triangles = shotpaint.read_mesh(bunny_path)
    painting = shotpaint.Painting(points, triangles)
    before = painting.leaves()
    centre = points[1000]
    painting.paint([centre, centre + [0.01, 0.0, 0.0]], radius=0.01, material=2)
    after = painting.leaves()
    assert len(after["triangles"]) > len(before["triangles"])
    assert painting.undo() and painting.undo_count == 0 and painting.redo_count == 1
    for key, value in painting.leaves().items():
        assert np.array_equal(value, before[key]), key
    assert painting.redo()
    for key, value in painting.leaves().items():
        assert np.array_equal(value, after[key]), key
    assert not painting.redo()


def test_codes_rebuild_the_painting_bit_for_bit(bunny_path):
    points, triangles = shotpaint.read_mesh(bunny_path)
    painting = shotpaint.Painting(points, triangles)
    painting.paint([points[1000], points[1000] + [0.02, 0.0, 0.0]], radius=0.012, material=2)
    painting.paint([points[20000]], radius=0.008, material=14)
    painting.paint([points[1000]], radius=0.004, material=0)  # an erased hole
    codes = painting.to_codes()
    assert len(codes) == len(triangles) and sum(1 for c in codes if c) > 100
    again = shotpaint.Painting(points, triangles)
    assert again.from_codes(codes) == 0
    a, b = painting.leaves(), again.leaves()
    for key in a:
        assert a[key].dtype == b[key].dtype and np.array_equal(a[key], b[key]), key
    assert again.undo_count == 0
    assert np.array_equal(painting.material_areas(), again.material_areas())


def test_live_strokes_sample_by_sample_match_one_call():
    points, triangles = grid(30, 1.0)
    path = [(0.3 + 0.02 * k, 0.5, 0.0) for k in range(20)]
    whole = shotpaint.Painting(points, triangles)
    whole.paint(path, radius=0.1, material=1)
    live = shotpaint.Painting(points, triangles)
    live.begin_stroke()
    for p in path:
        live.add_sample(p, 0.1, 1)
    assert live.end_stroke()
    live.kernel.settle()
    assert np.array_equal(whole.leaves()["materials"], live.leaves()["materials"])


def test_long_calls_let_other_python_threads_run(bunny_path):
    points, triangles = shotpaint.read_mesh(bunny_path)
    painting = shotpaint.Painting(points, triangles)
    stroke = points[np.arange(0, 30000, 60)]  # 500 samples across the bunny
    seen = []

    def other():
        time.sleep(0.02)
        seen.append(time.perf_counter())

    thread = threading.Thread(target=other)
    thread.start()
    painting.paint(stroke, radius=0.01, material=1)
    finished = time.perf_counter()
    thread.join()
    # With the GIL held through the stroke, the other thread could only
    # record its time after the stroke had finished.
    assert seen and seen[0] < finished - 0.01


@pytest.mark.parametrize("points, triangles, message", [
    (np.zeros((3, 2)), [[0, 1, 2]], "shape (n, 3)"),
    (np.zeros((3, 3)), [[0, 1, 3]], "row 0 uses vertex 3"),
    (np.zeros((3, 3)), [[0, -1, 2]], "uses vertex -1"),
    ([[0, 0, 0], [1, 0, float("nan")], [0, 1, 0]], [[0, 1, 2]], "row 1 is not finite"),
])
def test_bad_meshes_are_refused_with_the_row(points, triangles, message):
    with pytest.raises(shotpaint.InvalidInputError, match=message.replace("(", r"\(").replace(")", r"\)")):
        shotpaint.Painting(points, triangles)


def test_an_empty_mesh_is_a_topology_error():
    with pytest.raises(shotpaint.TopologyError):
        shotpaint.Painting(np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64))


def test_bad_strokes_are_refused_and_paint_nothing():
    points, triangles = grid(10, 1.0)
    painting = shotpaint.Painting(points, triangles)
    with pytest.raises(shotpaint.InvalidInputError, match="material 15"):
        painting.paint([0.5, 0.5, 0.0], radius=0.1, material=15)
    with pytest.raises(shotpaint.InvalidInputError, match="integer"):
        painting.paint([0.5, 0.5, 0.0], radius=0.1, material=1.5)
    with pytest.raises(shotpaint.InvalidInputError, match="one per point"):
        painting.paint([[0.5, 0.5, 0.0]] * 3, radius=[0.1, 0.1], material=1)
    with pytest.raises(shotpaint.InvalidInputError, match="radius"):
        painting.paint([0.5, 0.5, 0.0], radius=-0.1, material=1)
    assert painted_area(painting, 1) == 0.0 and painting.undo_count == 0


def test_bad_codes_are_refused_and_keep_the_painting():
    points, triangles = grid(4, 1.0)
    painting = shotpaint.Painting(points, triangles)
    painting.paint([0.5, 0.5, 0.0], radius=0.2, material=1)
    area = painted_area(painting, 1)
    with pytest.raises(shotpaint.InvalidInputError, match="32 triangles"):
        painting.from_codes(["4"] * 5)
    codes = [""] * len(triangles)
    codes[7] = "G"
    with pytest.raises(shotpaint.ParseError, match="triangle 7"):
        painting.from_codes(codes)
    with pytest.raises(shotpaint.InvalidInputError, match="entry 0"):
        painting.from_codes([3] + [""] * (len(triangles) - 1))
    assert painted_area(painting, 1) == area


def test_changed_triangles_are_the_ones_a_display_must_redraw():
    points, triangles = grid(40, 1.0)
    painting = shotpaint.Painting(points, triangles)
    painting.track_changes()
    before = painting.leaves()
    painting.paint([[0.3, 0.4, 0.0], [0.35, 0.4, 0.0]], radius=0.05, material=2)
    changed = painting.changed_triangles()
    assert changed.dtype == np.uint32 and len(changed) > 0
    assert len(changed) < len(triangles) / 4 and np.all(np.diff(changed.astype(np.int64)) > 0)
    after = painting.leaves()
    # Every base triangle whose leaves differ is reported.
    for t in range(len(triangles)):
        differs = (np.count_nonzero(before["base_of"] == t) != np.count_nonzero(after["base_of"] == t)
                   or np.any(after["materials"][after["base_of"] == t] != 0))
        if differs:
            assert t in changed, t
    assert len(painting.changed_triangles()) == 0
    # The changed triangles' leaves, as a display gets them, cover exactly
    # their part of the painted area.
    part = painting.leaf_triangles(changed)
    c = part["corners"]
    areas = 0.5 * np.linalg.norm(np.cross(c[:, 1] - c[:, 0], c[:, 2] - c[:, 0]), axis=1)
    assert areas[part["materials"] == 2].sum() == pytest.approx(painting.material_areas()[2], rel=1e-12)
    assert set(part["base_of"]) == set(changed)
    painting.undo()
    assert set(painting.changed_triangles()) >= set(changed)
    with pytest.raises(shotpaint.InvalidInputError, match="entry 0"):
        painting.leaf_triangles([len(triangles)])


def test_the_kernels_limits_and_names_come_from_the_module():
    assert shotpaint.MATERIAL_COUNT == 16  # ids 0..15
    assert shotpaint.MATERIALS_IN_3MF == 15  # what a saved painting carries: 0..14
    defaults = shotpaint.default_materials()
    assert [m["id"] for m in defaults] == list(range(shotpaint.MATERIAL_COUNT))
    assert defaults[0]["name"] == "Base" and defaults[3]["name"] == "Paint 3"
    assert len({m["color"] for m in defaults}) == shotpaint.MATERIAL_COUNT
    assert shotpaint.SPLIT_MODES == ("skin", "cut")
    points, triangles = grid(4, 1.0)
    painting = shotpaint.Painting(points, triangles)
    painting.paint([0.5, 0.5, 0.0], radius=0.2, material=shotpaint.MATERIALS_IN_3MF - 1)
    with pytest.raises(shotpaint.InvalidInputError, match="outside 0..14"):
        painting.paint([0.5, 0.5, 0.0], radius=0.2, material=shotpaint.MATERIALS_IN_3MF)
    assert len(painting.to_codes()) == len(triangles)
