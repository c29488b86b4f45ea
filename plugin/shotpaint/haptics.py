"""Painting with a stylus: a haptic session on a painting.

The force loop runs at ``rate_hz`` on its own thread (real-time priority
where the system allows it) and never waits for painting; call
:meth:`HapticSession.paint_step` about 30 times a second (a GUI timer) to
paint what the stylus touched, on your own thread. With ``device="sim"`` a
simulated hand reaches for the points given to :meth:`move_to` (the mouse).
"""

from . import _shotpaint
from .painting import _material

DEVICES = ("sim", "falcon", "spacemouse", "openhaptics")


class HapticSession:
    """The force loop and the paint loop on ``painting``.

    device: "sim", "falcon" (needs ``firmware``, the user's own copy),
    "spacemouse" or "openhaptics" (the vendor's libHD.so, or the file named
    by SHOTPAINT_OPENHAPTICS_LIB). A device that is absent or busy raises
    :class:`shotpaint.DeviceError` (the caller may fall back to "sim").
    radius and material: the sphere tool the stylus paints with (1..14).
    zoom > 1 scales hand motion down and stiffness up.
    """

    def __init__(self, painting, device="sim", radius=None, material=1, zoom=1.0, rate_hz=1000.0,
                 watchdog_ms=5.0, realtime=True, firmware=""):
        if device not in DEVICES:
            raise _shotpaint.InvalidInputError(
                f"device must be one of {', '.join(DEVICES)}, got {device!r}")
        if radius is None:
            radius = 0.02 * painting.diagonal
        for name, value in (("radius", radius), ("zoom", zoom), ("rate_hz", rate_hz),
                            ("watchdog_ms", watchdog_ms)):
            if not float(value) > 0.0:
                raise _shotpaint.InvalidInputError(f"{name} must be positive, got {value!r}")
        material = _material(material)
        if material == 0:
            raise _shotpaint.InvalidInputError("material: the stylus paints with 1..14")
        self._session = _shotpaint.HapticSession(
            painting.kernel, device, float(radius), material, float(zoom), float(rate_hz),
            float(watchdog_ms), bool(realtime), str(firmware))

    @property
    def device_name(self):
        return self._session.device_name

    @property
    def running(self):
        """False once the loop stopped: asked to, or a fault (see the report)."""
        return self._session.running

    def start(self):
        self._session.start()

    def move_to(self, point, paint):
        """Simulated device: reach for this model point, painting (button
        held) when ``paint`` is true."""
        x, y, z = (float(c) for c in point)
        self._session.move_to(x, y, z, bool(paint))

    def paint_step(self):
        """Paint what the stylus touched since the last call; returns the
        number of samples painted."""
        return self._session.paint_step()

    def state(self):
        """The newest tick: t, contact, tool (the proxy on the surface),
        device (the stylus in model units), force (newtons), normal, triangle, running."""
        return self._session.state()

    def stop(self):
        """Stop the loops (forces go to zero), paint what is left, and return
        the report: ticks, missed_deadlines, period_error_us and
        step_compute_us percentiles, realtime, stop_reason, faulted, device,
        strokes, samples_painted, paint_latency_us."""
        return self._session.stop()

    def __enter__(self):
        self.start()
        return self

    def __exit__(self, *exc):
        self.stop()
        return False
