"""The workbench overlay's per-sample update (paint_overlay.PaintOverlay.update)
outside FreeCAD: pivy's Coin nodes without a window, a real painting on the
69k bunny, 60 samples of one stroke, three rounds. With --against REV the
same strokes also run through paint_overlay.py as it was at git revision
REV, alternately, for a side-by-side comparison in one run.

    PYTHONPATH=build/release/python /usr/bin/python3 bench/overlay_update.py [--against REV] [MESH]
"""

import argparse
import importlib.util
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from pivy import coin

import shotpaint

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OVERLAY = "freecad_workbench/shotpaint_freecad/paint_overlay.py"


def load(path, name):
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("mesh", nargs="?",
                        default=os.path.join(ROOT, "..", "shared", "data", "meshes", "stanford-bunny.obj"))
    parser.add_argument("--against", metavar="REV", help="a git revision to compare with")
    args = parser.parse_args()
    coin.SoDB.init()
    variants = {"now": load(os.path.join(ROOT, OVERLAY), "overlay_now")}
    if args.against:
        text = subprocess.run(["git", "-C", ROOT, "show", f"{args.against}:{OVERLAY}"], check=True,
                              capture_output=True, text=True).stdout
        path = os.path.join(tempfile.mkdtemp(), "paint_overlay_then.py")
        with open(path, "w") as handle:
            handle.write(text)
        variants[args.against] = load(path, "overlay_then")
    points, triangles = shotpaint.read_mesh(args.mesh)
    lo, hi = points.min(axis=0), points.max(axis=0)
    path = np.linspace(lo + 0.3 * (hi - lo), lo + 0.7 * (hi - lo), 60)
    samples = [points[np.argmin(np.linalg.norm(points - p, axis=1))] for p in path]
    colors = np.random.default_rng(1).random((16, 3)).astype(np.float32)
    times = {name: [] for name in variants}
    for _ in range(3):
        for name, module in variants.items():
            painting = shotpaint.Painting(points, triangles)
            painting.track_changes()
            overlay = module.PaintOverlay()
            overlay.rebuild(painting, colors)
            painting.changed_triangles()
            radius = 0.02 * painting.diagonal
            painting.begin_stroke()
            for s in samples:
                painting.add_sample(s, radius, 1)
                t0 = time.perf_counter()
                overlay.update(painting.changed_triangles())
                times[name].append((time.perf_counter() - t0) * 1e3)
            painting.end_stroke()
    print(f"overlay update per sample, {len(triangles):,} triangles, radius 2 % of the diagonal")
    for name, values in times.items():
        v = np.asarray(values)
        print(f"  {name:>10}: n={len(v)}  p50 {np.percentile(v, 50):.2f} ms  "
              f"p90 {np.percentile(v, 90):.2f}  max {v.max():.2f}")


if __name__ == "__main__":
    sys.exit(main())
