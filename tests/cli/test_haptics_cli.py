"""`shotpaint haptics`: the force loop and the paint loop with the simulated
device (no hardware here), run the way a user runs them."""
import json
import os
import tempfile
import unittest

from test_cli import BIN, box_triangles, run, write_binary_stl

MESH_DIR = os.environ.get("SHOTPAINT_MESH_DIR", "")
# The machine is shared: a generous watchdog, so that only a real stall stops
# the loop here (the watchdog itself is tested in haptic_loop_test.cpp).
WATCHDOG = ["--watchdog-ms", "200"]


@unittest.skipUnless(BIN, "SHOTPAINT_BIN is not set")
class HapticsCliTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name
        self.box = self.path("box.stl")
        write_binary_stl(self.box, box_triangles((0, 0, 0), (40, 20, 10)))

    def tearDown(self):
        self.tmp.cleanup()

    def path(self, name):
        return os.path.join(self.dir, name)

    def info(self, path):
        r = run("info", path, "--json")
        self.assertEqual(r.returncode, 0, r.stderr)
        return json.loads(r.stdout)

    def haptics_run(self, *extra, device="sim"):
        r = run("haptics", "run", self.box, "--device", device, "--no-realtime", *WATCHDOG, *extra)
        self.assertEqual(r.returncode, 0, r.stderr)
        return r

    def test_list_names_the_simulated_device_and_what_it_looked_for(self):
        r = run("haptics", "list")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("simulated", r.stdout)
        self.assertIn("USB", r.stdout)
        self.assertIn("libHD.so", r.stdout)

    def test_a_simulated_stroke_paints_and_reports_its_timing(self):
        report, painted, session = self.path("r.json"), self.path("p.3mf"), self.path("s.jsonl")
        r = self.haptics_run("--duration", "2", "--radius", "2", "--report", report, "-o", painted,
                             "--record", session)
        self.assertIn("period error", r.stdout)
        with open(report) as f:
            rep = json.load(f)
        self.assertEqual(rep["ticks"], 2000)
        self.assertFalse(rep["faulted"])
        self.assertEqual(rep["stop_reason"], "duration reached")
        for key in ("period_error_us", "step_compute_us"):
            self.assertEqual(set(rep[key]), {"p50", "p99", "p999", "max"})
            self.assertLessEqual(rep[key]["p50"], rep[key]["max"])
        self.assertGreater(rep["step_compute_us"]["max"], 0.0)
        self.assertIn("realtime", rep)
        self.assertEqual(rep["strokes"], 1)
        self.assertGreater(rep["samples_painted"], 20)
        # The stroke runs along the top (z = 10) from x = 4 to 36: the painted
        # area is about its length times the brush's width.
        areas = {m["id"]: m["area"] for m in self.info(painted)["materials"]}
        self.assertGreater(areas.get(1, 0.0), 0.5 * 32 * 4)
        self.assertLess(areas.get(1, 0.0), 32 * 4 + 3.2 * 4)
        with open(session) as f:
            lines = [json.loads(l) for l in f]
        self.assertEqual(len(lines), rep["samples_painted"])
        for line in lines:
            self.assertAlmostEqual(line["p"][2], 10.0, places=6)  # on the top face
            self.assertEqual(line["b"], 1)
            self.assertGreater(line["f"][2], 0.0)  # the wall pushes up

    def test_the_recorded_session_paints_the_same_offline(self):
        live, session, offline = self.path("live.3mf"), self.path("s.jsonl"), self.path("off.3mf")
        self.haptics_run("--duration", "1.5", "--radius", "2", "-o", live, "--record", session)
        r = run("paint", self.box, "--strokes", session, "-o", offline)
        self.assertEqual(r.returncode, 0, r.stderr)
        a, b = self.info(live), self.info(offline)
        self.assertEqual(a["triangles"], b["triangles"])
        self.assertEqual(a["materials"], b["materials"])

    def test_a_session_can_be_played_back_by_the_simulated_device(self):
        session, again = self.path("s.jsonl"), self.path("again.jsonl")
        self.haptics_run("--duration", "1.5", "--radius", "2", "--record", session)
        self.haptics_run("--duration", "2", "--radius", "2", "--replay", session, "--record", again)
        with open(session) as f:
            first = [json.loads(l)["p"] for l in f]
        with open(again) as f:
            second = [json.loads(l)["p"] for l in f]
        self.assertGreater(len(second), 0.5 * len(first))
        # The hand follows the recording: the replayed stroke covers the same stretch.
        self.assertAlmostEqual(min(p[0] for p in second), min(p[0] for p in first), delta=2.0)
        self.assertAlmostEqual(max(p[0] for p in second), max(p[0] for p in first), delta=2.0)

    def test_zooming_in_makes_the_same_press_feel_stiffer(self):
        # The simulated hand aims the same model depth under the surface; at
        # zoom 2 that is twice the hand motion against the same device
        # stiffness, so the wall pushes back about twice as hard.
        def mean_push(zoom):
            session = self.path("z%s.jsonl" % zoom)
            self.haptics_run("--duration", "2", "--radius", "2", "--zoom", zoom, "--record", session)
            with open(session) as f:
                pushes = [json.loads(l)["f"][2] for l in f]
            self.assertGreater(len(pushes), 20)
            return sum(pushes) / len(pushes)
        one, two = mean_push("1"), mean_push("2")
        self.assertGreater(two / one, 1.6)
        self.assertLess(two / one, 2.4)

    def test_an_absent_device_falls_back_to_the_simulated_one(self):
        r = self.haptics_run("--duration", "0.3", device="falcon")
        self.assertIn("firmware", r.stderr)
        self.assertIn("using the simulated device", r.stderr)
        r = self.haptics_run("--duration", "0.3", device="spacemouse")
        self.assertIn("using the simulated device", r.stderr)

    @unittest.skipUnless(os.environ.get("SHOTPAINT_FAKE_HD"), "SHOTPAINT_FAKE_HD is not set")
    def test_openhaptics_runs_through_the_runtime_and_falls_back_without_it(self):
        # The fake HD runtime stands in for the vendor's libHD.so (no Touch here).
        from unittest import mock
        fake, report = os.environ["SHOTPAINT_FAKE_HD"], self.path("oh.json")
        with mock.patch.dict(os.environ, {"SHOTPAINT_OPENHAPTICS_LIB": fake}):
            r = self.haptics_run("--duration", "0.5", "--report", report, device="openhaptics")
            listed = run("haptics", "list")
        self.assertNotIn("using the simulated device", r.stderr)
        with open(report) as f:
            rep = json.load(f)
        self.assertGreater(rep["ticks"], 0)
        self.assertIn("Touch (OpenHaptics)", rep["device"])
        self.assertFalse(rep["faulted"], rep["stop_reason"])
        self.assertEqual(listed.returncode, 0, listed.stderr)
        self.assertIn("Touch (OpenHaptics): max force 3.3 N", listed.stdout)

        missing = self.path("nowhere/libHD.so")
        with mock.patch.dict(os.environ, {"SHOTPAINT_OPENHAPTICS_LIB": missing}):
            r = self.haptics_run("--duration", "0.3", "--report", report, device="openhaptics")
        self.assertIn("not found", r.stderr)
        self.assertIn(missing, r.stderr)
        self.assertIn("using the simulated device", r.stderr)
        with open(report) as f:
            self.assertEqual(json.load(f)["device"], "simulated")

    def test_bad_arguments_are_refused_and_nothing_is_written(self):
        out = self.path("o.3mf")
        for args, fragment in [(["--duration", "0"], "--duration"), (["--duration", "nan"], "--duration"),
                               (["--material", "0"], "--material"), (["--material", "16"], "--material"),
                               (["--radius", "-1"], "--radius"), (["--device", "joystick"], "--device"),
                               (["--rate", "0"], "--rate"), (["--zoom", "0"], "--zoom"),
                               (["--zoom", "-2"], "--zoom")]:
            with self.subTest(args=args):
                r = run("haptics", "run", self.box, "-o", out, *args)
                self.assertNotEqual(r.returncode, 0)
                self.assertIn(fragment, r.stderr)
                self.assertFalse(os.path.exists(out))
        r = run("haptics", "run", self.path("missing.stl"), "-o", out)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("missing.stl", r.stderr)
        self.assertFalse(os.path.exists(out))


if __name__ == "__main__":
    unittest.main()
