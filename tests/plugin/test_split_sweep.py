"""The split's robustness sweep, short: the first 20 cases of
bench/split_sweep.py's seed 1 (random dabs, strokes and two regions on ten
CAD parts made with FreeCAD, both modes, three thicknesses). The full sweep
and its figures are in docs/split_benchmarks.md."""

import os
import sys

import pytest

import shotpaint

BENCH = os.path.join(os.path.dirname(__file__), "..", "..", "bench")
CASES = 20
# Measured on this sweep when the test was written: 17 of 20 split (cases 3,
# 5 and 9 did not). Fewer is a regression.
AT_LEAST = 17


@pytest.fixture(scope="module")
def sweep():
    if not os.path.isdir("/usr/lib/freecad/lib"):
        pytest.skip("FreeCAD is not installed")
    sys.path.insert(0, BENCH)
    import split_sweep
    return split_sweep


def test_the_short_sweep_splits_and_every_split_passes_its_checks(sweep):
    parts = sweep.make_parts(sweep._part_module())
    assert len(parts) == 10
    results = []
    for n, (name, kind, strokes, mode, t) in enumerate(sweep.cases(parts, CASES, 1, shotpaint)):
        status, message, seconds, report = sweep.run_case(shotpaint, parts[name], strokes, mode, t)
        results.append((n, name, kind, mode, status, message))
        if status == sweep.SUCCESS:
            # run_case counts a split whose bodies fail a check as failed;
            # here the checks are read again from the report itself.
            assert all(b["valid"] and b["closed"] for b in report["bodies"])
            assert report["volume_sum_error"] <= 1e-6
            assert report["overlap_volume"] <= 1e-6 * report["input_volume"]
        else:
            # Whatever went wrong is said as the split's own message.
            assert message.startswith("split:"), (n, message)
    ok = sum(r[4] == sweep.SUCCESS for r in results)
    failures = "\n".join(f"  case {r[0]} ({r[1]}, {r[2]}, {r[3]}): {r[5]}" for r in results
                         if r[4] != sweep.SUCCESS)
    print(f"{ok} of {CASES} split\n{failures}")
    assert ok >= AT_LEAST, failures
