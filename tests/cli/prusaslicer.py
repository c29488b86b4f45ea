"""Slicing with the real PrusaSlicer (2.5) command line, and reading its G-code.

Used by the command-line tests to check that a painted 3MF written by
Shotpaint is sliced with the painted material on the right extruder. Runs
without a display: PrusaSlicer's command-line actions do not open a window.
"""

import math
import os
import shutil
import subprocess
import tempfile
from dataclasses import dataclass, field

PRUSA_SLICER = "/usr/bin/prusa-slicer"


def available():
    """Whether the PrusaSlicer binary is installed."""
    return os.access(PRUSA_SLICER, os.X_OK) or shutil.which("prusa-slicer") is not None


def _binary():
    if os.access(PRUSA_SLICER, os.X_OK):
        return PRUSA_SLICER
    found = shutil.which("prusa-slicer")
    if not found:
        raise FileNotFoundError("prusa-slicer is not installed")
    return found


def _per_extruder(value, extruders):
    return ",".join([str(value)] * extruders)


def run(args, timeout=600):
    """Runs prusa-slicer with `args` and no display; raises RuntimeError with
    its output when it fails."""
    env = dict(os.environ)
    env.pop("DISPLAY", None)
    env.pop("WAYLAND_DISPLAY", None)
    proc = subprocess.run([_binary()] + list(args), env=env, capture_output=True, text=True,
                          timeout=timeout)
    if proc.returncode != 0:
        raise RuntimeError("prusa-slicer %s failed (exit %d):\n%s\n%s" %
                           (" ".join(args), proc.returncode, proc.stdout[-4000:],
                            proc.stderr[-4000:]))
    return proc


def slice_to_gcode(model_path, extruders, gcode_path=None, extra_args=()):
    """Slices `model_path` for `extruders` identical 0.4 mm extruders without a
    wipe tower; returns the G-code text."""
    own_folder = None
    if gcode_path is None:
        own_folder = tempfile.mkdtemp(prefix="prusaslicer_")
        gcode_path = os.path.join(own_folder, "out.gcode")
    try:
        run(["--export-gcode",
             "--nozzle-diameter", _per_extruder(0.4, extruders),
             "--filament-diameter", _per_extruder(1.75, extruders),
             "--temperature", _per_extruder(200, extruders),
             "--first-layer-temperature", _per_extruder(200, extruders),
             "--no-wipe-tower",
             *extra_args,
             "--output", str(gcode_path), str(model_path)])
        with open(gcode_path, encoding="utf-8", errors="replace") as f:
            return f.read()
    finally:
        if own_folder:
            shutil.rmtree(own_folder, ignore_errors=True)


def export_3mf(model_path, out_path):
    """Loads `model_path` and saves it again with PrusaSlicer's own 3MF writer."""
    run(["--export-3mf", "--output", str(out_path), str(model_path)])


@dataclass
class Extrusion:
    """One extruding G1 move; `role` is PrusaSlicer's ;TYPE: comment before it
    ("Perimeter", "Top solid infill", "Skirt/Brim", ...)."""
    tool: int
    z: float
    start: tuple
    end: tuple
    role: str = ""

    @property
    def length(self):
        return math.hypot(self.end[0] - self.start[0], self.end[1] - self.start[1])


@dataclass
class ToolStats:
    moves: int = 0
    length: float = 0.0
    centroid: tuple = (math.nan, math.nan)  # length-weighted XY midpoint of the moves
    layers: set = field(default_factory=set)  # z heights the tool extruded at


def parse_extrusions(gcode):
    """Every extruding move of the G-code: `T<n>` selects a tool, a G1 whose E
    increases (absolute E, M82) or is positive (relative E, M83) extrudes."""
    tool, x, y, z, e = 0, 0.0, 0.0, 0.0, 0.0
    relative_e = False
    role = ""
    moves = []
    for raw in gcode.splitlines():
        if raw.startswith(";TYPE:"):
            role = raw[len(";TYPE:"):].strip()
            continue
        line = raw.split(";", 1)[0].strip()
        if not line:
            continue
        words = line.split()
        cmd = words[0].upper()
        if cmd[0] == "T" and cmd[1:].isdigit():
            tool = int(cmd[1:])
            continue
        if cmd == "M82":
            relative_e = False
        elif cmd == "M83":
            relative_e = True
        elif cmd == "G92":
            for w in words[1:]:
                if w[0].upper() == "E":
                    e = float(w[1:])
        elif cmd in ("G0", "G1"):
            values = {w[0].upper(): float(w[1:]) for w in words[1:] if len(w) > 1 and w[0].upper() in "XYZEF"}
            nx, ny = values.get("X", x), values.get("Y", y)
            z = values.get("Z", z)
            extruded = False
            if "E" in values:
                if relative_e:
                    extruded = values["E"] > 0
                else:
                    extruded = values["E"] > e
                    e = values["E"]
            if extruded and (nx, ny) != (x, y):
                moves.append(Extrusion(tool, z, (x, y), (nx, ny), role))
            x, y = nx, ny
    return moves


def summarize(moves, z_min=-math.inf, z_max=math.inf, skip_roles=("Skirt/Brim",)):
    """Per tool, the moves with z_min <= z <= z_max and a role not in
    `skip_roles` (by default the skirt, which is not part of the object):
    count, length, centroid, layers."""
    stats = {}
    sums = {}
    for m in moves:
        if not z_min <= m.z <= z_max or m.role in skip_roles:
            continue
        s = stats.setdefault(m.tool, ToolStats())
        s.moves += 1
        s.length += m.length
        s.layers.add(round(m.z, 3))
        mx, my = (m.start[0] + m.end[0]) / 2, (m.start[1] + m.end[1]) / 2
        acc = sums.setdefault(m.tool, [0.0, 0.0])
        acc[0] += m.length * mx
        acc[1] += m.length * my
    for tool, s in stats.items():
        if s.length > 0:
            s.centroid = (sums[tool][0] / s.length, sums[tool][1] / s.length)
    return stats


def slice_and_summarize(model_path, extruders, **kwargs):
    """Slices and returns (moves, per-tool summary of the whole print)."""
    moves = parse_extrusions(slice_to_gcode(model_path, extruders, **kwargs))
    return moves, summarize(moves)
