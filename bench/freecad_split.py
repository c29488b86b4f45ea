# The split of bench/split_vs_freecad.py done the way a user of FreeCAD
# 0.20.2's Part workbench would, for comparison with `shotpaint split`.
# Run by freecadcmd (never by another Python), with the inputs in the
# environment, since freecadcmd opens its other arguments as documents:
#
#   SHOTPAINT_FC_CASE=case.json SHOTPAINT_FC_MODE=skin|cut \
#   [SHOTPAINT_FC_OUT=result.json] [SHOTPAINT_FC_STEP=bodies.step] \
#   [SHOTPAINT_FC_MAX_POINTS=40] \
#   freecadcmd bench/freecad_split.py </dev/null
#
# case.json is written by split_case (part file, boundary curves on the
# faces, thickness, direction, a point inside the painted region).
#   skin: B-spline through the curve's points -> projected onto the part
#         along the direction, near side kept (what Part "Projection on
#         surface" does) -> Boolean fragments (generalFuse) imprint it
#         on the faces -> the faces inside it (flood fill from the painted
#         point, stopping at the curve) -> 3D offset of that patch inward by
#         t, filled (makeOffsetShape, fill=True) -> Common and Cut with the part.
#   cut:  B-spline through the points -> extruded along the direction from
#         one side of the part to the other -> Slice (BOPTools.SplitAPI.slice,
#         "Split") -> pieces inside the swept curve are the painted material.
# Every step is timed with time.perf_counter; the checks (valid, closed,
# volumes summing to the part's, pairwise overlap, skin volume against area x
# t) are timed apart and decide whether the run counts as a success. The
# result is printed as one JSON line after "SPLIT_RESULT_JSON " and written
# to SHOTPAINT_FC_OUT when given; the bodies are exported as STEP (timed
# apart too) when SHOTPAINT_FC_STEP is given. SHOTPAINT_FC_MAX_POINTS: how
# many of a curve's points the B-spline goes through (0: all), 40 as
# shotpaint's own split uses.
import json
import math
import os
import sys
import time
import traceback

import FreeCAD
import MeshPart
import Part
from BOPTools import SplitAPI

# Accepted errors of the volume sum and of the overlap (of the part's
# volume): what FreeCAD can measure (see check), not the 1e-6 shotpaint
# holds itself to with a more accurate integration.
VOLUME_SUM_TOLERANCE = 1e-3
OVERLAP_TOLERANCE = 1e-3


class Steps:
    def __init__(self):
        self.seconds = []
        self._name = None

    def begin(self, name):
        now = time.perf_counter()
        if self._name is not None:
            self.seconds.append({"step": self._name, "seconds": now - self._start})
        self._name = name
        self._start = now

    @property
    def current(self):
        return self._name

    def end(self):
        self.begin(None)

    def total(self, names=None):
        return sum(s["seconds"] for s in self.seconds if names is None or s["step"] in names)


def vec(p):
    return FreeCAD.Vector(float(p[0]), float(p[1]), float(p[2]))


def thinned(points, closed, most):
    # As shotpaint does: a B-spline through a few dozen of the smooth curve's
    # points carries it; through hundreds it has as many knots.
    if most <= 0 or len(points) <= most:
        return points
    if closed:
        return [points[k * len(points) // most] for k in range(most)]
    return [points[k * (len(points) - 1) // (most - 1)] for k in range(most)]


def boundary_edge(curve, most):
    points = [vec(p) for p in thinned(curve["points"], curve["closed"], most)]
    spline = Part.BSplineCurve()
    spline.interpolate(points, PeriodicFlag=bool(curve["closed"]))
    return spline.toShape()


def near(shape, other, tolerance):
    return shape.distToShape(other)[0] <= tolerance


def painted_faces(split, curve_edges, inside, tolerance):
    # The user's selection: the face under the painted point and every face
    # reached from it without crossing the boundary curve.
    faces = split.Faces
    seed = min(range(len(faces)), key=lambda i: faces[i].distToShape(Part.Vertex(inside))[0])
    on_curve = {}
    edge_faces = {}
    for i, f in enumerate(faces):
        for e in f.Edges:
            key = e.hashCode()
            edge_faces.setdefault(key, []).append(i)
            if key not in on_curve:
                middle = e.valueAt(0.5 * (e.FirstParameter + e.LastParameter))
                on_curve[key] = near(Part.Vertex(middle), curve_edges, tolerance)
    chosen, todo = {seed}, [seed]
    while todo:
        i = todo.pop()
        for e in faces[i].Edges:
            key = e.hashCode()
            if on_curve[key]:
                continue
            for j in edge_faces[key]:
                if j not in chosen:
                    chosen.add(j)
                    todo.append(j)
    return [faces[i] for i in sorted(chosen)], len(faces)


def skin_split(solid, case, curves, steps, most, info):
    t = float(case["thickness"])
    steps.begin("B-spline through the curve points")
    edges = [boundary_edge(c, most) for c in curves]
    steps.begin("projecting the curves onto the part")
    # Part "Projection on surface" projects along a direction (the view's);
    # it also finds the far side, which the user leaves out. (The normal
    # projection, Shape.project, gave no edge on the near side of the
    # toothbrush's and the screw's faces.)
    direction = vec(case["direction"])
    projected = Part.Compound([solid.makeParallelProjection(Part.Wire([e]), direction)
                               for e in edges])
    kept = [e for e in projected.Edges if any(near(e, c, 0.05 * t) for c in edges)]
    info["projected_edges"] = len(projected.Edges)
    info["kept_edges"] = len(kept)
    if not kept:
        raise RuntimeError("the projection gave no edge near the curve")
    on_part = Part.Compound(kept)
    steps.begin("imprinting the curves (Boolean fragments)")
    pieces = SplitAPI.booleanFragments([solid, on_part], "Standard", 0.0)
    if len(pieces.Solids) != 1:
        raise RuntimeError("Boolean fragments gave %d solids" % len(pieces.Solids))
    split = pieces.Solids[0]
    steps.begin("selecting the painted faces")
    faces, total = painted_faces(split, on_part, vec(case["inside_point"]), 1e-3 * t)
    info["patch_faces"] = len(faces)
    info["split_faces"] = total
    if len(faces) >= total:
        raise RuntimeError("the curve does not fence off a region: every face was selected")
    patch = faces[0] if len(faces) == 1 else Part.Shell(faces)
    info["patch_area"] = patch.Area
    steps.begin("offsetting the patch inward (3D offset, fill)")
    tool = patch.makeOffsetShape(-t, 1e-7, False, False, 0, 0, True)
    if tool.isNull() or not tool.Solids:
        raise RuntimeError("the filled offset gave no solid")
    steps.begin("common and cut with the part")
    skin = solid.common(tool)
    substrate = solid.cut(tool)
    steps.end()
    return [("substrate", s) for s in substrate.Solids] + [("skin", s) for s in skin.Solids]


def point_in_polygon(p, polygon):
    inside = False
    n = len(polygon)
    for i in range(n):
        (x1, y1), (x2, y2) = polygon[i], polygon[(i + 1) % n]
        if (y1 > p[1]) != (y2 > p[1]) and p[0] < x1 + (p[1] - y1) * (x2 - x1) / (y2 - y1):
            inside = not inside
    return inside


def segment_distance(p, a, b):
    ax, ay = b[0] - a[0], b[1] - a[1]
    length2 = ax * ax + ay * ay
    s = 0.0 if length2 == 0.0 else max(0.0, min(1.0, ((p[0] - a[0]) * ax + (p[1] - a[1]) * ay) / length2))
    return math.hypot(p[0] - a[0] - s * ax, p[1] - a[1] - s * ay)


def inside_or_on(p, polygon, margin):
    if point_in_polygon(p, polygon):
        return True
    n = len(polygon)
    return any(segment_distance(p, polygon[i], polygon[(i + 1) % n]) <= margin for i in range(n))


def cut_split(solid, case, curves, steps, most, info):
    d = vec(case["direction"])
    d.normalize()
    length = solid.BoundBox.DiagonalLength
    steps.begin("B-spline through the curve points")
    edges = [boundary_edge(c, most) for c in curves]
    steps.begin("extruding the curves along the direction")
    tubes = []
    for e in edges:
        start = e.copy()
        start.translate(-length * d)
        tubes.append(start.extrude(2.0 * length * d))
    steps.begin("slicing the part")
    sliced = SplitAPI.slice(solid, tubes, "Split", 0.0)
    pieces = sliced.Solids
    steps.begin("classifying the pieces")
    # Seen along d, a piece inside a sweep has no point clearly outside its
    # curve (its points on the sweep lie on the curve); the substrate has.
    u = d.cross(FreeCAD.Vector(1, 0, 0) if abs(d.x) < 0.9 else FreeCAD.Vector(0, 1, 0))
    u.normalize()
    v = d.cross(u)
    polygons = [[(vec(p).dot(u), vec(p).dot(v)) for p in c["points"]] for c in curves]
    margin = 1e-3 * length
    bodies = []
    for piece in pieces:
        points = [p for e in piece.Edges for p in e.discretize(16)]
        inside = any(all(inside_or_on((p.dot(u), p.dot(v)), poly, margin) for p in points)
                     for poly in polygons)
        bodies.append(("cut" if inside else "substrate", piece))
    steps.end()
    info["pieces"] = len(pieces)
    return bodies


def mesh_volume(shape, deflection):
    mesh = MeshPart.meshFromShape(Shape=shape, LinearDeflection=deflection,
                                  AngularDeflection=0.1, Relative=False)
    return mesh.Volume


def check(solid, bodies, case, mode, info):
    # Shape.Volume is OCCT's plain Gauss rule, and on faces trimmed by a
    # split it can be far off (the screw's skin: 45.0 by it, 49.25 by a fine
    # mesh; shotpaint's own skin read back from STEP: 96.2). FreeCAD 0.20 has
    # nothing more accurate, so the volumes are also measured on fine meshes
    # (deflection 1e-4 of the part's size), and a result counts as correct
    # when either measure agrees within VOLUME_SUM_TOLERANCE.
    deflection = 1e-4 * solid.BoundBox.DiagonalLength
    part_volume = solid.Volume
    part_mesh_volume = mesh_volume(solid, deflection)
    report = {"bodies": [], "part_volume": part_volume, "part_mesh_volume": part_mesh_volume,
              "problems": []}
    total = total_mesh = 0.0
    for name, body in bodies:
        closed = all(s.isClosed() for s in body.Shells) and len(body.Shells) > 0
        volume = body.Volume
        body_mesh = mesh_volume(body, deflection)
        total += volume
        total_mesh += body_mesh
        report["bodies"].append({"name": name, "valid": body.isValid(), "closed": closed,
                                 "volume": volume, "mesh_volume": body_mesh})
    report["volume_sum_error"] = abs(total - part_volume) / part_volume
    report["mesh_volume_sum_error"] = abs(total_mesh - part_mesh_volume) / part_mesh_volume
    overlap = 0.0
    for i in range(len(bodies)):
        for j in range(i + 1, len(bodies)):
            overlap += max(0.0, bodies[i][1].common(bodies[j][1]).Volume)
    report["overlap_volume"] = overlap
    names = [n for n, _ in bodies]
    problems = report["problems"]
    if "substrate" not in names:
        problems.append("no substrate")
    painted = "skin" if mode == "skin" else "cut"
    if painted not in names:
        problems.append("no %s body" % painted)
    for b in report["bodies"]:
        if not b["valid"]:
            problems.append("%s invalid" % b["name"])
        if not b["closed"]:
            problems.append("%s open" % b["name"])
        if not b["mesh_volume"] > 0.0:
            problems.append("%s has volume %g" % (b["name"], b["mesh_volume"]))
    if min(report["volume_sum_error"], report["mesh_volume_sum_error"]) > VOLUME_SUM_TOLERANCE:
        problems.append("volumes sum %.3g off (mesh: %.3g)"
                        % (report["volume_sum_error"], report["mesh_volume_sum_error"]))
    if overlap > OVERLAP_TOLERANCE * part_volume:
        problems.append("bodies overlap by %.3g" % overlap)
    if mode == "skin" and "patch_area" in info:
        # A skin t thick under the patch: area x t, less on a convex surface.
        skin = sum(b["mesh_volume"] for b in report["bodies"] if b["name"] == "skin")
        ratio = skin / (info["patch_area"] * float(case["thickness"]))
        report["skin_volume_over_area_t"] = ratio
        if not 0.8 <= ratio <= 1.05:
            problems.append("skin volume is %.3g x area x t" % ratio)
    return report


def main():
    case_path = os.environ["SHOTPAINT_FC_CASE"]
    mode = os.environ.get("SHOTPAINT_FC_MODE", "skin")
    most = int(os.environ.get("SHOTPAINT_FC_MAX_POINTS", "40"))
    with open(case_path) as f:
        case = json.load(f)
    with open(case["curves"]) as f:
        curves = [c for c in json.load(f)["curves"] if c["materials"][0] == case["material"]]
    steps = Steps()
    out = {"route": "freecad", "freecad": ".".join(FreeCAD.Version()[:3]), "case": case["name"],
           "mode": mode, "max_points": most, "info": {}}
    split_steps = []
    try:
        steps.begin("reading the part")
        shape = Part.read(case["part"])
        if len(shape.Solids) != 1:
            raise RuntimeError("the part has %d solids" % len(shape.Solids))
        solid = shape.Solids[0]
        if mode == "skin":
            bodies = skin_split(solid, case, curves, steps, most, out["info"])
        elif mode == "cut":
            bodies = cut_split(solid, case, curves, steps, most, out["info"])
        else:
            raise ValueError("mode must be skin or cut, got " + mode)
        split_steps = [s["step"] for s in steps.seconds if s["step"] != "reading the part"]
        started = time.perf_counter()
        out["check"] = check(solid, bodies, case, mode, out["info"])
        out["check_seconds"] = time.perf_counter() - started
        out["ok"] = not out["check"]["problems"]
        if not out["ok"]:
            out["failure"] = "wrong result: " + "; ".join(out["check"]["problems"])
        if os.environ.get("SHOTPAINT_FC_STEP"):
            started = time.perf_counter()
            Part.Compound([b for _, b in bodies]).exportStep(os.environ["SHOTPAINT_FC_STEP"])
            out["write_seconds"] = time.perf_counter() - started
    except Exception as e:  # every failure is a result, reported as such
        failed_in = steps.current or "checking the bodies"
        steps.end()
        out["ok"] = False
        out["failure"] = "%s: %s" % (failed_in, e)
        out["traceback"] = traceback.format_exc()
    out["steps"] = steps.seconds
    out["read_seconds"] = steps.total(["reading the part"])
    out["split_seconds"] = steps.total(split_steps) if split_steps else None
    line = json.dumps(out)
    if os.environ.get("SHOTPAINT_FC_OUT"):
        with open(os.environ["SHOTPAINT_FC_OUT"], "w") as f:
            f.write(line + "\n")
    print("SPLIT_RESULT_JSON " + line)
    sys.stdout.flush()


main()
