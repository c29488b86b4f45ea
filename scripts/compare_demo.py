#!/usr/bin/env python3
"""Compares two folders of `shotpaint demo` results file by file, leaving out
only what differs between two runs of the same program: times (the report's
step seconds, STEP's FILE_NAME time stamp, zip entry times), the order in
which OCCT writes the bodies' colour styles, and PNG metadata (only pixels
count). Prints one line per file and exits 1 when any differs.

    scripts/compare_demo.py out/demo_before out/demo_after
"""

import json
import os
import re
import sys
import zipfile
import zlib

ENTITY = re.compile(r"#(\d+)\s*=\s*(.*?);\s*$", re.S)
REF = re.compile(r"#(\d+)")


def step_entities(path):
    """(header lines without the time stamp, {id: text}, ids in file order)."""
    text = open(path, encoding="latin-1").read()
    head, _, data = text.partition("DATA;")
    header = [l for l in head.splitlines() if not l.startswith("FILE_NAME(")]
    entities, order = {}, []
    for chunk in data.split(";\n"):
        m = ENTITY.match(chunk.strip() + ";")
        if m:
            entities[int(m.group(1))] = " ".join(m.group(2).split())
            order.append(int(m.group(1)))
    return header, entities, order


def styles_start(entities, order):
    for i, e in enumerate(order):
        if entities[e].startswith("MECHANICAL_DESIGN_GEOMETRIC_PRESENTATION_REPRESENTATION"):
            return i
    return len(order)


def same_step(a, b):
    ha, ea, oa = step_entities(a)
    hb, eb, ob = step_entities(b)
    if ha != hb:
        return False, "header"
    sa, sb = styles_start(ea, oa), styles_start(eb, ob)
    if oa[:sa] != ob[:sb] or any(ea[i] != eb[i] for i in oa[:sa]):
        return False, "geometry"
    # The colour styles: each presentation with its references expanded
    # (those into the geometry above stay as ids: that part is identical).
    def expanded(entities, tail, i, depth=0):
        if i not in tail or depth > 50:
            return f"#{i}"
        return REF.sub(lambda m: expanded(entities, tail, int(m.group(1)), depth + 1), entities[i])
    ta, tb = set(oa[sa:]), set(ob[sb:])
    top_a = sorted(expanded(ea, ta, i) for i in oa[sa:]
                   if ea[i].startswith("MECHANICAL_DESIGN_GEOMETRIC_PRESENTATION_REPRESENTATION"))
    top_b = sorted(expanded(eb, tb, i) for i in ob[sb:]
                   if eb[i].startswith("MECHANICAL_DESIGN_GEOMETRIC_PRESENTATION_REPRESENTATION"))
    return top_a == top_b, "colour styles" if top_a != top_b else "same but for time stamp and style order"


def png_pixels(path):
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    at, ihdr, idat = 8, b"", b""
    while at < len(data):
        n = int.from_bytes(data[at:at + 4], "big")
        kind, body = data[at + 4:at + 8], data[at + 8:at + 8 + n]
        if kind == b"IHDR":
            ihdr = body
        elif kind == b"IDAT":
            idat += body
        at += 12 + n
    return ihdr, zlib.decompress(idat)


def zip_members(path):
    with zipfile.ZipFile(path) as z:
        return {n: z.read(n) for n in z.namelist()}


def report_json(path):
    d = json.load(open(path))
    steps = [s["step"] for s in d.pop("steps")]
    return d, steps


def report_md(path):
    # The step table's seconds change from run to run.
    return [re.sub(r"\| [0-9.]+ \|$", "| s |", re.sub(r"\*\*[0-9.]+\*\*", "**s**", l))
            for l in open(path, encoding="utf-8").read().splitlines()]


def compare(a, b):
    name = os.path.basename(a)
    if name.endswith(".step") or name.endswith(".stp"):
        return same_step(a, b)
    if name.endswith(".png"):
        return png_pixels(a) == png_pixels(b), "pixels"
    if name.endswith(".3mf"):
        return zip_members(a) == zip_members(b), "zip members"
    if name == "report.json":
        return report_json(a) == report_json(b), "all but the seconds"
    if name == "report.md":
        return report_md(a) == report_md(b), "all but the seconds"
    return open(a, "rb").read() == open(b, "rb").read(), "bytes"


def files(folder):
    out = []
    for root, _, names in os.walk(folder):
        out += [os.path.relpath(os.path.join(root, n), folder) for n in names]
    return sorted(out)


def main():
    if len(sys.argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    a, b = sys.argv[1:]
    fa, fb = files(a), files(b)
    differ = False
    for f in sorted(set(fa) | set(fb)):
        if f not in fa or f not in fb:
            print(f"ONLY IN {'the first' if f in fa else 'the second'}: {f}")
            differ = True
            continue
        same, how = compare(os.path.join(a, f), os.path.join(b, f))
        print(f"{'same' if same else 'DIFFERS'}  {f}  ({how})")
        differ = differ or not same
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
