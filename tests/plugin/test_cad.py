"""shotpaint.CadPart: FreeCAD shapes crossing as BRep text, painted and split."""

import os
import sys

import numpy as np
import pytest

import shotpaint

FREECAD_LIB = "/usr/lib/freecad/lib"
BOX = (80.0, 40.0, 20.0)


@pytest.fixture(scope="module")
def Part():
    if not os.path.isdir(FREECAD_LIB):
        pytest.skip("FreeCAD is not installed")
    sys.path.append(FREECAD_LIB)
    import FreeCAD  # noqa: F401  (Part needs it loaded first)
    import Part as part_module
    return part_module


def dab(painting, material=1, radius=6.0):
    stroke = [[34.0 + 3.0 * k, 20.0, BOX[2]] for k in range(5)]
    return painting.paint(stroke, radius=radius, material=material)


def test_a_freecad_box_crosses_and_comes_back(Part):
    box = Part.makeBox(*BOX)
    part = shotpaint.CadPart.from_brep_text(box.exportBrepToString())
    assert part.solid_count == 1 and part.face_count == 6
    assert part.volume == pytest.approx(80 * 40 * 20, rel=1e-12)
    back = Part.Shape()
    back.importBrepFromString(part.brep_text())
    assert back.isValid() and back.Volume == pytest.approx(box.Volume, rel=1e-12)


def test_a_painted_box_splits_into_a_skin_and_a_substrate_freecad_accepts(Part, tmp_path):
    part = shotpaint.CadPart.from_brep_text(Part.makeBox(*BOX).exportBrepToString())
    painting = part.tessellate()
    assert len(part.face_of) == len(painting.base_triangles)
    assert dab(painting)["contact"]
    steps = []
    split = part.split(painting, materials=[{"id": 1, "name": "TPE grip", "color": "#2060c0"}],
                       thickness=2.0, on_step=steps.append)
    assert steps[:2] == ["filtering sharp corners", "tracing and smoothing the boundaries"]
    report = split.report()
    assert [b["material"] for b in report["bodies"]][1] == "TPE grip"
    assert report["volume_sum_error"] < 1e-9
    bodies = split.bodies()
    assert len(bodies) == 2 and bodies[1]["color"] == "#2060c0"
    volumes = []
    for body, measured in zip(bodies, report["bodies"]):
        shape = Part.Shape()
        shape.importBrepFromString(body["brep"])
        assert shape.isValid() and len(shape.Solids) == 1
        # FreeCAD's own Shape.Volume (a plain Gauss rule) agrees with the
        # split's adaptive one: the bodies' faces are cut at their spans.
        assert shape.Volume == pytest.approx(measured["volume"], rel=1e-6)
        volumes.append(shape.Volume)
    assert sum(volumes) == pytest.approx(80 * 40 * 20, rel=1e-6)
    # The skin is 2 thick under the dab: its volume is its area times 2.
    area = painting.material_areas()[1]
    assert volumes[1] == pytest.approx(2.0 * area, rel=0.05)
    split.write_step(tmp_path / "bodies.step")
    again = shotpaint.CadPart.read(tmp_path / "bodies.step")
    assert again.solid_count == 2
    split.write_3mf(tmp_path / "bodies.3mf")
    split.write_stl(tmp_path / "stl")
    assert len(os.listdir(tmp_path / "stl")) == 2


def test_a_step_callback_that_raises_stops_the_split(Part):
    part = shotpaint.CadPart.from_brep_text(Part.makeBox(*BOX).exportBrepToString())
    painting = part.tessellate()
    dab(painting)

    def cancel(name):
        raise KeyboardInterrupt(f"cancelled at {name}")

    with pytest.raises(KeyboardInterrupt, match="cancelled at"):
        part.split(painting, on_step=cancel)


def test_bad_splits_are_refused_with_the_reason(Part):
    part = shotpaint.CadPart.from_brep_text(Part.makeBox(*BOX).exportBrepToString())
    with pytest.raises(shotpaint.InvalidInputError, match="tessellate"):
        part.split(None)
    painting = part.tessellate()
    with pytest.raises(shotpaint.InvalidInputError, match="nothing is painted"):
        part.split(painting)
    dab(painting)
    with pytest.raises(shotpaint.InvalidInputError, match="mode"):
        part.split(painting, mode="melt")
    with pytest.raises(shotpaint.InvalidInputError, match="thickness"):
        part.split(painting, thickness=-1.0)
    with pytest.raises(shotpaint.InvalidInputError, match="direction"):
        part.split(painting, mode="cut", direction=[0, 0, 0])
    with pytest.raises(shotpaint.InvalidInputError, match="entry 0"):
        part.split(painting, materials=[{"id": 99}])
    other = shotpaint.Painting(painting.base_points[:, [1, 0, 2]], painting.base_triangles)
    with pytest.raises(shotpaint.InvalidInputError, match="tessellation"):
        part.split(other)


def test_a_painted_end_is_cut_off_by_the_plane_across_its_border(Part):
    # A cylinder's end painted by a dab wider than it: the border runs round
    # the side, no sweep along the end's normal can cut (it would slide down
    # the side), so auto spans the border with its plane and says so.
    part = shotpaint.CadPart.from_brep_text(Part.makeCylinder(10, 60).exportBrepToString())
    painting = part.tessellate()
    painting.paint([[0.0, 0.0, 60.0]], radius=14.0, material=1)
    assert shotpaint.CUT_SURFACES == ("auto", "sweep", "span")
    caps = {}
    for surface in ("auto", "span"):
        steps = []
        split = part.split(painting, mode="cut", surface=surface, on_step=steps.append)
        report = split.report()
        assert [b["name"] for b in report["bodies"]] == ["substrate", "Paint 1 (cut)"]
        assert report["volume_sum_error"] < 1e-6 and report["overlap_volume"] < 1e-6
        assert any("spanning each region's border instead" in s for s in steps) == (surface == "auto")
        caps[surface] = report["bodies"][1]["volume"]
        # The cap is the cylinder above a plane (the border's mean plane,
        # level to within a leaf): a disc of radius 10 times its height,
        # about 60 - sqrt(14^2 - 10^2) = 50.2 and up.
        shape = Part.Shape()
        shape.importBrepFromString(split.bodies()[1]["brep"])
        height = 60.0 - shape.BoundBox.ZMin
        assert caps[surface] == pytest.approx(np.pi * 100.0 * height, rel=1e-3)
        assert 7.0 < height < 11.0
    assert caps["auto"] == caps["span"]
    with pytest.raises(shotpaint.InvalidInputError, match="wraps round|run along"):
        part.split(painting, mode="cut", surface="sweep")
    with pytest.raises(shotpaint.InvalidInputError, match="not one of auto, sweep, span"):
        part.split(painting, mode="cut", surface="plate")


def test_touching_regions_over_a_fillet_get_skins_that_meet(Part, tmp_path):
    # Issue 15's case: on a cylinder R 10, 80 long, with 2 mm fillets, made
    # in FreeCAD and saved as STEP, a band of material 1 round the side at
    # z = 72 crossed by a stroke of material 2 from the side at z = 66 up
    # over the fillet onto the top. (The same shape handed over as BRep text
    # is tessellated a little differently, and its split still fails: "the
    # Boolean for the Paint 2 skins failed", docs/molding_split.md.)
    cylinder = Part.makeCylinder(10, 80)
    shape = cylinder.makeFillet(2.0, [e for e in cylinder.Edges if type(e.Curve).__name__ == "Circle"])
    shape.exportStep(str(tmp_path / "handle.step"))
    part = shotpaint.CadPart.read(tmp_path / "handle.step")
    painting = part.tessellate()
    band = [[10 * np.cos(a), 10 * np.sin(a), 72.0] for a in np.linspace(0, 2 * np.pi, 65)]
    painting.paint(band, radius=1.7, material=1)
    path = [[10.0, 0.0, z] for z in np.arange(66.0, 78.01, 0.5)]
    path += [[8 + 2 * np.cos(t), 0.0, 78 + 2 * np.sin(t)] for t in np.linspace(0, np.pi / 2, 8)]
    path += [[x, 0.0, 80.0] for x in np.arange(8.0, 3.9, -0.5)]
    painting.paint(path, radius=2.26, material=2)
    report = part.split(painting, thickness=1.0).report()
    assert [b["name"] for b in report["bodies"]] == ["substrate", "Paint 1 skin", "Paint 2 skin"]
    assert all(b["valid"] and b["closed"] for b in report["bodies"])
    # Each its own body, no gap (the volumes add up) and no overlap.
    assert report["volume_sum_error"] < 1e-6
    assert report["overlap_volume"] < 1e-6 * report["input_volume"]
    for skin in report["skin_thickness"]:
        assert skin["median"] == pytest.approx(1.0, rel=0.01)


SCREW = "/usr/share/opencascade/data/step/screw.step"  # Debian's occt-misc


@pytest.mark.parametrize("mode", ["skin", "cut"])
def test_freecad_measures_every_body_as_the_report_does(Part, tmp_path, mode):
    # OCCT's sample screw with a pad on its shank (bench/split_vs_freecad.py's
    # case): the skin's side wall is one spline of many spans round the
    # border, where FreeCAD's Shape.Volume was 13 % off. Both routes a
    # designer meets: the bodies as the workbench hands them over (BRep
    # text), and the STEP file opened in FreeCAD.
    if not os.path.exists(SCREW):
        pytest.skip("occt-misc (OCCT's sample parts) is not installed")
    part = shotpaint.CadPart.read(SCREW)
    painting = part.tessellate()
    painting.paint([[-22.898, -0.826, z] for z in np.arange(-20.0, -12.9, 1.0)], radius=2.5,
                   material=1)
    split = part.split(painting, mode=mode, thickness=1.0, direction=[-1.0, 0.0, 0.0])
    report = split.report()
    assert len(report["bodies"]) == 2
    for body, measured in zip(split.bodies(), report["bodies"]):
        shape = Part.Shape()
        shape.importBrepFromString(body["brep"])
        assert shape.isValid()
        assert shape.Volume == pytest.approx(measured["volume"], rel=1e-6), measured["name"]
    split.write_step(tmp_path / "bodies.step")
    read = Part.Shape()
    read.read(str(tmp_path / "bodies.step"))
    assert len(read.Solids) == 2
    for solid, measured in zip(read.Solids, report["bodies"]):
        assert solid.isValid()
        assert solid.Volume == pytest.approx(measured["volume"], rel=1e-6), measured["name"]


def test_text_that_is_not_brep_is_a_parse_error():
    with pytest.raises(shotpaint.ParseError):
        shotpaint.CadPart.from_brep_text("not a shape")
    with pytest.raises(shotpaint.InvalidInputError):
        shotpaint.CadPart.from_brep_text(b"bytes")


def test_a_real_step_part_is_read_and_tessellated():
    path = "/usr/share/opencascade/data/step/screw.step"
    if not os.path.exists(path):
        pytest.skip("occt-misc is not installed")
    part = shotpaint.CadPart.read(path)
    part.check("screw.step")
    painting = part.tessellate()
    assert len(painting.base_triangles) > 1000
    assert set(np.unique(part.face_of)) == set(range(part.face_count))


def box_mesh(size):
    """The 12 outward triangles of the box [0, size]."""
    x, y, z = size
    points = np.array([[x * (k & 1), y * ((k >> 1) & 1), z * ((k >> 2) & 1)] for k in range(8)], float)
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    triangles = [t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))]
    return points, np.array(triangles)


def test_a_painted_closed_mesh_splits_with_cgal(tmp_path):
    painting = shotpaint.Painting(*box_mesh(BOX))
    dab(painting)
    split = shotpaint.split_mesh(painting, thickness=2.0)
    report = split.report()
    assert len(report["bodies"]) == 2
    assert all(b["closed"] and b["valid"] for b in report["bodies"])
    assert report["volume_sum_error"] < 1e-6
    bodies = split.bodies()
    assert bodies[0]["name"] == "substrate" and bodies[1]["material_id"] == 1
    assert bodies[1]["triangles"].max() < len(bodies[1]["points"])
    split.write_3mf(tmp_path / "bodies.3mf")
    split.write_stl(tmp_path / "stl")
    assert len(os.listdir(tmp_path / "stl")) == 2
    with pytest.raises(shotpaint.InvalidInputError, match="thickness"):
        shotpaint.split_mesh(painting, thickness=0.0)


def test_a_painted_end_of_a_mesh_is_cut_off_by_a_surface_spanning_its_border():
    # The box mesh's end (x = 80, a 40 x 20 face) under a dab wider than it:
    # the border runs round the four sides at x = 50 to 62, no sweep along
    # the end's normal cuts (the region wraps round), and auto spans the
    # border with a faired patch (CGAL's hole filling) inside the box.
    painting = shotpaint.Painting(*box_mesh(BOX))
    assert painting.paint([[80.0, 20.0, 10.0]], radius=30.0, material=1)["contact"]
    bodies = {}
    for surface in ("span", "auto"):
        split = shotpaint.split_mesh(painting, mode="cut", surface=surface)
        report = split.report()
        assert [b["name"] for b in report["bodies"]] == ["substrate", "Paint 1 (cut)"]
        assert all(b["closed"] and b["valid"] for b in report["bodies"])
        assert report["volume_sum_error"] < 1e-9 and report["overlap_volume"] < 1e-6
        end = report["bodies"][1]["volume"]
        assert 40 * 20 * (80 - 62) < end < 40 * 20 * (80 - 50)
        points = split.bodies()[1]["points"]
        assert points[:, 0].min() > 49.0 and points[:, 0].max() == pytest.approx(80.0)
        bodies[surface] = end
    assert bodies["auto"] == pytest.approx(bodies["span"], rel=1e-12)
    # The sweep alone cannot cut it (here its tube grazes the box's edge).
    with pytest.raises(shotpaint.Error, match="cut of 'Paint 1'"):
        shotpaint.split_mesh(painting, mode="cut", surface="sweep")
