#!/usr/bin/python3
"""Shotpaint's CAD split against the same split done with FreeCAD's tools.

For each part (split_case's three) and mode (skin, cut), runs `shotpaint
split` and `freecadcmd bench/freecad_split.py` alternately (the order
swapped every repetition), N times each in the same run, and prints medians
(min-max) in seconds and the ratio FreeCAD / shotpaint:

  split    the split from the boundary curves to the bodies. Shotpaint: the
           steps of its report between tracing and the checks (curves put on
           the faces, imprint, face materials, thicken, Booleans; or sweep and
           Booleans; then the bodies' faces cut at their spans so that
           FreeCAD's Shape.Volume is right, also shown alone as "of which
           faces"). FreeCAD: B-spline, projection, Boolean fragments, face
           selection, offset, Common/Cut; or B-spline, extrude, slice,
           classify. Reading the part and writing the bodies are left out
           of both; shotpaint's
           tessellating, painting and tracing (which make the curves FreeCAD
           is given) are listed apart.
  check    each route's own checks of its result, which differ: shotpaint
           checks the input, measures the skin's thickness, and integrates
           volumes to ~1e-6 (check_bodies); freecad_split.py uses
           isValid/isClosed, Shape.Volume and fine-mesh volumes, overlaps by
           Common (tolerance 1e-3).
  process  the wall time of the whole process (start-up, read, everything,
           STEP written), as a user waits for it.

A run counts as a failure when the program fails or its own check does not
pass. Run with Debian's /usr/bin/python3 (FreeCAD's own is started as
freecadcmd). Usage:

  /usr/bin/python3 bench/split_vs_freecad.py --build build-bench4 --runs 5 \\
      --json split_vs_freecad.json
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
PARTS = ["toothbrush", "screw", "linkrods"]
MODES = ["skin", "cut"]
READ = {"reading the part"}
WRITE = {"writing", "writing the report"}
# Cutting the bodies' faces at their spans, so that FreeCAD measures them right:
# part of the split (timed in it), also shown on its own.
FACES = "cutting faces for FreeCAD's volumes"
PREPARE = {"tessellating", "painting", "filtering sharp corners",
           "tracing and smoothing the boundaries"}


def is_check(step):
    return (step == "checking the part and the painting" or step == "checking the bodies"
            or step.startswith("measuring"))


def run_ours(args, case, mode, folder):
    out_step = os.path.join(folder, "ours_%s_%s.step" % (case["name"], mode))
    report = os.path.join(folder, "ours_%s_%s.json" % (case["name"], mode))
    if os.path.exists(report):
        os.remove(report)
    command = [args.shotpaint, "split", case["part"], "--strokes", case["strokes"],
               "--mode", mode, "--thickness", repr(case["thickness"]),
               "--direction=" + ",".join(repr(x) for x in case["direction"]),
               "-o", out_step, "--report", report]
    started = time.perf_counter()
    done = subprocess.run(command, stdin=subprocess.DEVNULL, capture_output=True, text=True)
    wall = time.perf_counter() - started
    result = {"route": "shotpaint", "process_seconds": wall, "command": command}
    if done.returncode != 0 or not os.path.exists(report):
        result.update(ok=False, failure=(done.stderr.strip() or done.stdout.strip())[-500:])
        return result
    with open(report) as f:
        r = json.load(f)
    steps = r["steps"]
    result["steps"] = steps
    result["read_seconds"] = sum(s["seconds"] for s in steps if s["step"] in READ)
    result["prepare_seconds"] = sum(s["seconds"] for s in steps if s["step"] in PREPARE)
    result["check_seconds"] = sum(s["seconds"] for s in steps if is_check(s["step"]))
    result["write_seconds"] = sum(s["seconds"] for s in steps if s["step"] in WRITE)
    result["split_seconds"] = sum(s["seconds"] for s in steps
                                  if s["step"] not in READ | PREPARE | WRITE
                                  and not is_check(s["step"]))
    result["faces_seconds"] = sum(s["seconds"] for s in steps if s["step"] == FACES)
    result["bodies"] = r["bodies"]
    result["volume_sum_error"] = r["volume_sum_error"]
    result["overlap_volume"] = r["overlap_volume"]
    problems = ["%s %s" % (b["name"], "invalid" if not b["valid"] else "open")
                for b in r["bodies"] if not (b["valid"] and b["closed"])]
    if r["volume_sum_error"] > 1e-6:
        problems.append("volumes sum %.3g off" % r["volume_sum_error"])
    if r["overlap_volume"] > 1e-6 * r["input_volume"]:
        problems.append("overlap %.3g" % r["overlap_volume"])
    if len(r["bodies"]) < 2:
        problems.append("%d bodies" % len(r["bodies"]))
    result["ok"] = not problems
    if problems:
        result["failure"] = "wrong result: " + "; ".join(problems)
    return result


def run_freecad(args, case, mode, folder, case_file):
    out = os.path.join(folder, "freecad_%s_%s.json" % (case["name"], mode))
    if os.path.exists(out):
        os.remove(out)
    env = dict(os.environ, SHOTPAINT_FC_CASE=case_file, SHOTPAINT_FC_MODE=mode,
               SHOTPAINT_FC_OUT=out, SHOTPAINT_FC_MAX_POINTS=str(args.max_points),
               SHOTPAINT_FC_STEP=os.path.join(folder, "freecad_%s_%s.step" % (case["name"], mode)))
    command = [args.freecadcmd, os.path.join(HERE, "freecad_split.py")]
    started = time.perf_counter()
    done = subprocess.run(command, stdin=subprocess.DEVNULL, capture_output=True, text=True,
                          env=env)
    wall = time.perf_counter() - started
    if not os.path.exists(out):
        return {"route": "freecad", "ok": False, "process_seconds": wall,
                "failure": "freecadcmd exited %d without a result: %s"
                           % (done.returncode, (done.stderr or done.stdout).strip()[-500:])}
    with open(out) as f:
        result = json.load(f)
    result["process_seconds"] = wall
    return result


def spread(values):
    values = [v for v in values if v is not None]
    if not values:
        return None
    return {"median": statistics.median(values), "min": min(values), "max": max(values),
            "n": len(values)}


def shown(s):
    if s is None:
        return "-"
    return "%.3g [%.3g-%.3g]" % (s["median"], s["min"], s["max"])


def ok_values(runs, key):
    return [r.get(key) for r in runs if r.get("ok")]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build", default="build-bench4", help="build folder (shotpaint, split_case)")
    parser.add_argument("--shotpaint", help="the shotpaint program (default BUILD/cli/shotpaint)")
    parser.add_argument("--freecadcmd", default="freecadcmd")
    parser.add_argument("--cases", help="split_case's folder (default BUILD/bench/split_cases; "
                        "written by split_case when missing)")
    parser.add_argument("--work", help="folder for the bodies and reports (default BUILD/bench/split_runs)")
    parser.add_argument("--runs", type=int, default=5, help="repetitions of each route")
    parser.add_argument("--parts", default=",".join(PARTS))
    parser.add_argument("--modes", default=",".join(MODES))
    parser.add_argument("--max-points", type=int, default=40,
                        help="curve points FreeCAD's B-spline goes through (0: all)")
    parser.add_argument("--json", help="write the results here")
    args = parser.parse_args()
    args.shotpaint = args.shotpaint or os.path.join(args.build, "cli", "shotpaint")
    cases_dir = args.cases or os.path.join(args.build, "bench", "split_cases")
    work = args.work or os.path.join(args.build, "bench", "split_runs")
    os.makedirs(work, exist_ok=True)
    if not os.path.isdir(cases_dir):
        subprocess.run([os.path.join(args.build, "bench", "split_case"), cases_dir], check=True)

    load_before = os.getloadavg()
    results = []
    for part in args.parts.split(","):
        case_file = os.path.abspath(os.path.join(cases_dir, part, "case.json"))
        with open(case_file) as f:
            case = json.load(f)
        for mode in args.modes.split(","):
            runs = {"shotpaint": [], "freecad": []}
            for k in range(args.runs):
                order = ["shotpaint", "freecad"] if k % 2 == 0 else ["freecad", "shotpaint"]
                for route in order:
                    r = (run_ours(args, case, mode, work) if route == "shotpaint"
                         else run_freecad(args, case, mode, work, case_file))
                    runs[route].append(r)
                    print("  %-10s %-4s %-9s run %d: %s split %s s, process %.2f s" % (
                        part, mode, route, k + 1, "ok" if r.get("ok") else "FAILED",
                        "%.3f" % r["split_seconds"] if r.get("split_seconds") is not None else "-",
                        r["process_seconds"]), file=sys.stderr)
            row = {"part": part, "mode": mode, "painted_where": case["painted_where"],
                   "thickness": case["thickness"], "direction": case["direction"], "runs": runs}
            for route, rs in runs.items():
                row[route] = {key: spread(ok_values(rs, key + "_seconds"))
                              for key in ("split", "faces", "check", "process", "read", "prepare",
                                          "write")}
                row[route]["failures"] = [r.get("failure") for r in rs if not r.get("ok")]
            ours, theirs = row["shotpaint"], row["freecad"]
            for key in ("split", "process"):
                if ours[key] and theirs[key]:
                    row[key + "_ratio"] = theirs[key]["median"] / ours[key]["median"]
            results.append(row)

    print()
    print("medians [min-max] in seconds over %d runs; ratio = FreeCAD / shotpaint" % args.runs)
    header = ("part", "mode", "shotpaint split", "of which faces", "FreeCAD split", "ratio",
              "shotpaint check",
              "FreeCAD check", "shotpaint process", "FreeCAD process", "failures")
    lines = [header]
    for row in results:
        o, f = row["shotpaint"], row["freecad"]
        fails = ["shotpaint %d/%d" % (len(o["failures"]), args.runs)] if o["failures"] else []
        fails += ["FreeCAD %d/%d" % (len(f["failures"]), args.runs)] if f["failures"] else []
        lines.append((row["part"], row["mode"], shown(o["split"]), shown(o["faces"]),
                      shown(f["split"]),
                      "%.2f" % row["split_ratio"] if "split_ratio" in row else "-",
                      shown(o["check"]), shown(f["check"]), shown(o["process"]),
                      shown(f["process"]), ", ".join(fails) or "none"))
    widths = [max(len(str(line[i])) for line in lines) for i in range(len(header))]
    for line in lines:
        print("  ".join(str(c).ljust(w) for c, w in zip(line, widths)))
    for row in results:
        for route in ("shotpaint", "freecad"):
            for failure in sorted(set(row[route]["failures"])):
                print("%s %s, %s failed: %s" % (row["part"], row["mode"], route, failure))
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"runs": args.runs, "max_points": args.max_points,
                       "loadavg_before": load_before, "loadavg_after": os.getloadavg(),
                       "results": results}, f, indent=1)
            f.write("\n")


if __name__ == "__main__":
    main()
