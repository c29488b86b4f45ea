"""shotpaint.HapticSession: the force loop and the paint loop driven from Python."""

import os
import time

import numpy as np
import pytest

import shotpaint
from conftest import grid


def test_the_simulated_stylus_presses_and_paints_where_the_mouse_leads():
    points, triangles = grid(30, 100.0)  # a 100 x 100 plate, facing +z
    painting = shotpaint.Painting(points, triangles)
    session = shotpaint.HapticSession(painting, device="sim", radius=4.0, material=3,
                                      realtime=False, watchdog_ms=200.0)
    assert session.device_name == "simulated"
    forces = []
    with session:
        session.move_to([30.0, 50.0, 10.0], paint=False)  # above the plate
        time.sleep(0.3)
        for k in range(30):  # down into the plate and along it, at ~30 Hz
            session.move_to([30.0 + 1.5 * k, 50.0, -3.0], paint=True)
            time.sleep(1 / 30)
            session.paint_step()
            s = session.state()
            if s["contact"]:
                forces.append(s["force"])
        session.move_to([75.0, 50.0, 10.0], paint=False)
        time.sleep(0.2)
        session.paint_step()
        report = session.stop()
    assert not session.running
    assert report["ticks"] > 500 and not report["faulted"]
    assert report["samples_painted"] > 5 and report["strokes"] >= 1
    assert forces, "the stylus never touched the plate"
    f = np.array(forces)
    # The plate pushes back up, along its normal.
    assert np.all(f[:, 2] > 0) and np.median(np.abs(f[:, :2]).max(axis=1) / f[:, 2]) < 0.5
    # Paint along the path the stylus took, nowhere else.
    leaves = painting.leaves()
    painted = leaves["materials"] == 3
    assert painted.any()
    corners = leaves["points"][leaves["triangles"][painted]]
    centres = corners.mean(axis=1)
    assert np.all(np.abs(centres[:, 1] - 50.0) < 4.0 + 1.0)
    assert centres[:, 0].min() > 30.0 - 5.0 and centres[:, 0].max() < 75.0 + 5.0
    assert session.stop() == report  # stopping twice gives the same report


def test_devices_that_cannot_be_had_raise_device_error(tmp_path, monkeypatch):
    points, triangles = grid(4, 10.0)
    painting = shotpaint.Painting(points, triangles)
    with pytest.raises(shotpaint.DeviceError, match="firmware"):
        shotpaint.HapticSession(painting, device="falcon")
    monkeypatch.setenv("SHOTPAINT_OPENHAPTICS_LIB", str(tmp_path / "libHD.so"))
    with pytest.raises(shotpaint.DeviceError, match="libHD.so"):
        shotpaint.HapticSession(painting, device="openhaptics")


def test_bad_session_arguments_are_refused():
    points, triangles = grid(4, 10.0)
    painting = shotpaint.Painting(points, triangles)
    with pytest.raises(shotpaint.InvalidInputError, match="device"):
        shotpaint.HapticSession(painting, device="glove")
    with pytest.raises(shotpaint.InvalidInputError, match="1..14"):
        shotpaint.HapticSession(painting, material=0)
    with pytest.raises(shotpaint.InvalidInputError, match="radius"):
        shotpaint.HapticSession(painting, radius=-1.0)
    session = shotpaint.HapticSession(painting, realtime=False)
    with pytest.raises(shotpaint.InvalidInputError):
        session.move_to([float("nan"), 0.0, 0.0], paint=True)
    assert session.stop() == {}  # never started: nothing to report
