#!/usr/bin/python3
"""The split's robustness sweep: many random paintings on many kinds of CAD
part, split in both modes and several thicknesses, as a designer would try
them. Every case either succeeds (and its bodies pass the checks: valid,
closed, volumes summing to the part's within 1e-6, no overlap) or is
counted with its message. Prints a line per case and a summary; --json
writes every case.

    /usr/bin/python3 bench/split_sweep.py --build build/release [--cases 200] [--seed 1]
        [--parts filleted_cylinder,bottle] [--json sweep.json]

The parts are made here with FreeCAD's Part module (FreeCAD 0.20.2 as a
library, as a FreeCAD user would model them) or read from occt-misc's sample
files; none comes from ../shared. tests/plugin/test_split_sweep.py runs a
short fixed version of it.
"""

import argparse
import json
import math
import os
import random
import sys
import time

FREECAD_LIB = "/usr/lib/freecad/lib"
OCCT_DATA = "/usr/share/opencascade/data"

# Accepted at once: a refusal that names what the user can change is not a
# crash, but the sweep still counts it apart from the successes.
SUCCESS, REFUSED, FAILED = "ok", "refused", "failed"


def _part_module():
    if FREECAD_LIB not in sys.path:
        sys.path.append(FREECAD_LIB)
    import FreeCAD  # noqa: F401,E402 (before Part: Part alone crashes the interpreter)
    import Part  # noqa: E402 (FreeCAD's, found through FREECAD_LIB)
    return Part


# ---- Parts --------------------------------------------------------------------

def _filleted(shape, radius, edge_filter=lambda e: True):
    return shape.makeFillet(radius, [e for e in shape.Edges if edge_filter(e)])


def _is_circle(edge):
    return type(edge.Curve).__name__ == "Circle"


def make_parts(Part):
    """{name: BRep text} of the parts the sweep paints, each a valid solid."""
    from FreeCAD import Vector
    shapes = {}
    shapes["filleted_cylinder"] = _filleted(Part.makeCylinder(10, 80), 2.0, _is_circle)
    box = Part.makeBox(60, 40, 20)
    shapes["chamfered_box"] = box.makeChamfer(2.0, box.Edges)
    shapes["filleted_box"] = _filleted(Part.makeBox(60, 40, 20), 3.0)
    shapes["filleted_cone"] = _filleted(Part.makeCone(15, 8, 40), 1.5, _is_circle)
    # A bottle-like profile revolved about z: B-spline side, flat bottom and top.
    profile = [Vector(0, 0, 0), Vector(12, 0, 0), Vector(14, 0, 10), Vector(13, 0, 30),
               Vector(9, 0, 42), Vector(5, 0, 48), Vector(5, 0, 55), Vector(0, 0, 55)]
    spline = Part.BSplineCurve()
    spline.interpolate(profile[1:7])
    wire = Part.Wire([Part.LineSegment(profile[0], profile[1]).toShape(), spline.toShape(),
                      Part.LineSegment(profile[6], profile[7]).toShape(),
                      Part.LineSegment(profile[7], profile[0]).toShape()])
    shapes["revolved"] = Part.Face(wire).revolve(Vector(0, 0, 0), Vector(0, 0, 1), 360)
    # A handle lofted through ellipses, as the bundled toothbrush is.
    sections = []
    for x, w, h in ((0, 6, 4.5), (30, 8, 6), (70, 9.5, 7), (110, 7, 5), (150, 3.8, 3), (190, 5, 3)):
        # Major axis along y, minor along z, in the plane x = const.
        e = Part.Ellipse(Vector(x, w, 0), Vector(x, 0, h), Vector(x, 0, 0))
        sections.append(Part.Wire([e.toShape()]))
    shapes["loft"] = Part.makeLoft(sections, True, False)
    out = {}
    for name, shape in shapes.items():
        solid = shape if shape.ShapeType == "Solid" else (shape.Solids[0] if shape.Solids else None)
        if solid is not None and solid.isValid():
            out[name] = solid.exportBrepToString()
    for name, path in (("bottle", "occ/bottle.brep"), ("screw", "step/screw.step"),
                       ("linkrods", "step/linkrods.step"), ("pump_nut", "occ/Pump_Nut.brep")):
        full = os.path.join(OCCT_DATA, path)
        if not os.path.exists(full):
            continue
        shape = Part.read(full)
        solids = [s for s in shape.Solids if s.isValid()]
        if solids:
            out[name] = max(solids, key=lambda s: s.Volume).exportBrepToString()
    return out


# ---- Paintings ----------------------------------------------------------------

def _surface_point(rng, points, triangles, cumulative):
    pick = rng.random() * cumulative[-1]
    lo, hi = 0, len(cumulative) - 1
    while lo < hi:
        mid = (lo + hi) // 2
        if cumulative[mid] < pick:
            lo = mid + 1
        else:
            hi = mid
    a, b, c = (points[i] for i in triangles[lo])
    u, v = rng.random(), rng.random()
    if u + v > 1:
        u, v = 1 - u, 1 - v
    return [a[k] + u * (b[k] - a[k]) + v * (c[k] - a[k]) for k in range(3)], lo


def _areas(points, triangles):
    out, total = [], 0.0
    for i, j, k in triangles:
        a, b, c = points[i], points[j], points[k]
        ab = [b[n] - a[n] for n in range(3)]
        ac = [c[n] - a[n] for n in range(3)]
        cross = [ab[1] * ac[2] - ab[2] * ac[1], ab[2] * ac[0] - ab[0] * ac[2],
                 ab[0] * ac[1] - ab[1] * ac[0]]
        total += 0.5 * math.sqrt(sum(x * x for x in cross))
        out.append(total)
    return out


def random_painting(rng, points, triangles, size):
    """A painting a designer might make: strokes as lists of (points, radius,
    material). One dab, one stroke, or two regions (which may touch)."""
    cumulative = _areas(points, triangles)
    kind = rng.choice(["dab", "stroke", "two regions"])

    def dab(material):
        p, _ = _surface_point(rng, points, triangles, cumulative)
        return [[p], rng.uniform(0.04, 0.15) * size, material]

    def stroke(material):
        p, _ = _surface_point(rng, points, triangles, cumulative)
        q, _ = _surface_point(rng, points, triangles, cumulative)
        # A short straight stroke towards another surface point, its samples
        # left where they are: samples off the surface paint nothing.
        span = min(1.0, 0.25 * size / max(1e-9, math.dist(p, q)))
        n = 8
        path = [[p[k] + span * (q[k] - p[k]) * s / (n - 1) for k in range(3)] for s in range(n)]
        return [path, rng.uniform(0.03, 0.08) * size, material]

    if kind == "dab":
        return kind, [dab(1)]
    if kind == "stroke":
        return kind, [stroke(1)]
    return kind, [dab(1), stroke(2)]


# ---- One case -----------------------------------------------------------------

def run_case(shotpaint, brep, painting_strokes, mode, thickness_fraction):
    """(status, message, seconds, report) of one split."""
    part = shotpaint.CadPart.from_brep_text(brep)
    painting = part.tessellate()
    for points, radius, material in painting_strokes:
        painting.paint(points, radius=radius, material=material)
    points = painting.base_points
    size = float((points.max(0) - points.min(0)).min())
    thickness = thickness_fraction * size
    start = time.monotonic()
    try:
        split = part.split(painting, mode=mode, thickness=thickness)
    except shotpaint.InvalidInputError as e:
        return REFUSED, str(e), time.monotonic() - start, None
    except shotpaint.Error as e:
        return FAILED, str(e), time.monotonic() - start, None
    seconds = time.monotonic() - start
    report = split.report()
    problems = [f"{b['name']} invalid" for b in report["bodies"] if not b["valid"]]
    problems += [f"{b['name']} open" for b in report["bodies"] if not b["closed"]]
    if report["volume_sum_error"] > 1e-6:
        problems.append(f"volumes sum to the part's within {report['volume_sum_error']:.2g}")
    if report["overlap_volume"] > 1e-6 * report["input_volume"]:
        problems.append(f"bodies overlap by {report['overlap_volume']:.3g}")
    if problems:
        return FAILED, "checks: " + "; ".join(problems), seconds, report
    return SUCCESS, f"{len(report['bodies'])} bodies", seconds, report


def cases(parts, count, seed, shotpaint):
    """count (part, kind, strokes, mode, thickness) cases, reproducible from seed."""
    rng = random.Random(seed)
    meshes = {}
    names = sorted(parts)
    for n in range(count):
        name = names[n % len(names)]
        if name not in meshes:
            part = shotpaint.CadPart.from_brep_text(parts[name])
            painting = part.tessellate()
            p = painting.base_points
            meshes[name] = (p.tolist(), painting.base_triangles.tolist(),
                            float((p.max(0) - p.min(0)).min()))
        points, triangles, size = meshes[name]
        kind, strokes = random_painting(rng, points, triangles, size)
        mode = rng.choice(["skin", "skin", "cut"])
        thickness = rng.choice([0.02, 0.05, 0.1])
        yield name, kind, strokes, mode, thickness


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default="build/release", help="the build folder (python/ in it)")
    parser.add_argument("--cases", type=int, default=200)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--parts", default="", help="comma-separated part names (default: all)")
    parser.add_argument("--json", default="", help="write every case here")
    parser.add_argument("--only", default="", help="comma-separated case numbers to run (the rest are drawn, not run)")
    args = parser.parse_args(argv)
    sys.path.insert(0, os.path.join(os.path.abspath(args.build), "python"))
    import shotpaint  # noqa: E402 (the build's)
    parts = make_parts(_part_module())
    if args.parts:
        wanted = set(args.parts.split(","))
        parts = {k: v for k, v in parts.items() if k in wanted}
    print(f"parts: {', '.join(sorted(parts))}", flush=True)
    results = []
    only = {int(x) for x in args.only.split(",") if x}
    for n, (name, kind, strokes, mode, thickness) in enumerate(cases(parts, args.cases, args.seed,
                                                                    shotpaint)):
        if only and n not in only:
            continue
        status, message, seconds, _ = run_case(shotpaint, parts[name], strokes, mode, thickness)
        results.append({"case": n, "part": name, "painting": kind, "mode": mode,
                        "thickness_fraction": thickness, "status": status, "message": message,
                        "seconds": seconds, "strokes": strokes})
        print(f"{n:4d} {name:18s} {kind:12s} {mode:4s} t={thickness:<5} {status:8s} "
              f"{seconds:7.2f}s  {message}", flush=True)
    summary = {s: sum(r["status"] == s for r in results) for s in (SUCCESS, REFUSED, FAILED)}
    times = sorted(r["seconds"] for r in results if r["status"] == SUCCESS)
    median = times[len(times) // 2] if times else float("nan")
    print(f"\n{len(results)} cases: {summary[SUCCESS]} ok "
          f"({100.0 * summary[SUCCESS] / max(1, len(results)):.1f} %), {summary[REFUSED]} refused, "
          f"{summary[FAILED]} failed; median split {median:.2f} s")
    for r in results:
        if r["status"] != SUCCESS:
            print(f"  case {r['case']} ({r['part']}, {r['painting']}, {r['mode']}): {r['message']}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"summary": summary, "cases": results}, f, indent=1)
    return 0 if summary[FAILED] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
