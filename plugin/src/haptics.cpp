// A haptic session for Python: the 1 kHz force loop on its own thread and
// the paint loop stepped by the caller (the workbench's 30 Hz timer), so
// painting happens on the caller's thread, never under the force loop. The
// simulated device follows targets the caller gives (the mouse).
#include <pybind11/stl.h>

#include <cmath>
#include <cstdlib>
#include <memory>

#include "arrays.h"
#include "bindings.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/paint/painted_mesh.h"
#include "shotpaint/haptics/falcon_device.h"
#include "shotpaint/haptics/haptic_loop.h"
#include "shotpaint/haptics/libusb_transport.h"
#include "shotpaint/haptics/openhaptics_device.h"
#include "shotpaint/haptics/paint_loop.h"
#include "shotpaint/haptics/proxy_renderer.h"
#include "shotpaint/haptics/simulated_device.h"
#include "shotpaint/haptics/spacemouse.h"
#include "shotpaint/haptics/surface_contact.h"
#include "shotpaint/haptics/usb_ids.h"

namespace py = pybind11;
using namespace shotpaint::haptics;

namespace shotpaint::python {
namespace {

py::dict percentiles(const Percentiles& p) {
  py::dict d;
  d["p50"] = p.p50;
  d["p99"] = p.p99;
  d["p999"] = p.p999;
  d["max"] = p.max;
  return d;
}

std::vector<double> xyz(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

class HapticSession {
 public:
  HapticSession(PaintedMesh& painting, const std::string& device, double radius, int material,
                double zoom, double rate_hz, double watchdog_ms, bool realtime,
                const std::string& firmware)
      : painting_(painting) {
    if (material < 1 || material >= kMaterialCount) {
      throw InvalidInputError("material " + std::to_string(material) + " is not a paint (1.." +
                              std::to_string(kMaterialCount - 1) + ")");
    }
    if (!(rate_hz > 0.0) || !std::isfinite(rate_hz))
      throw InvalidInputError("rate must be positive");
    const double tick_s = 1.0 / rate_hz;
    device_ = open(device, tick_s, firmware);
    const DeviceCapabilities& caps = device_->capabilities();
    mapping_ = fit_workspace(bounding_box(painting.base()),
                             caps.workspace_radius_m > 0.0 ? caps.workspace_radius_m : 0.04);
    mapping_.zoom = zoom;
    mapping_.validate();
    ProxyOptions proxy;
    proxy.stiffness = mapping_.stiffness_per_unit(
        0.5 * (caps.max_stiffness_n_per_m > 0 ? caps.max_stiffness_n_per_m : 1000.0));
    proxy.damping = mapping_.damping_per_unit(0.1 * caps.max_damping_ns_per_m);
    renderer_ = std::make_unique<ProxyRenderer>(painting.base(), proxy);
    contact_ = std::make_unique<SurfaceContact>(*renderer_, mapping_);
    LoopOptions loop;
    loop.rate_hz = rate_hz;
    loop.realtime = realtime;
    loop.watchdog_ms = watchdog_ms;
    loop_ = std::make_unique<HapticLoop>(*device_, *contact_, loop);
    PaintLoopOptions paint;
    paint.radius = radius;
    paint.material = static_cast<Material>(material);
    paint_ = std::make_unique<PaintLoop>(painting, paint);
  }

  ~HapticSession() { stop(); }

  const std::string& device_name() const { return device_->capabilities().name; }

  void start() {
    if (started_) throw InvalidInputError("the haptic session was started already");
    started_ = true;
    loop_->start();
  }

  // Mouse mode: the simulated hand reaches for this model point.
  void move_to(const Vec3& model_point, bool paint) {
    if (simulated_ == nullptr) throw InvalidInputError("move_to drives the simulated device only");
    if (!model_point.allFinite()) throw InvalidInputError("move_to: the point is not finite");
    simulated_->set_target(mapping_.to_device(model_point), paint ? 1u : 0u);
  }

  std::size_t paint_step() {
    py::gil_scoped_release unlocked;
    return paint_->step(loop_->contacts());
  }

  py::dict state() {
    const ContactEvent e = loop_->display().read();
    py::dict d;
    d["t"] = e.t_s;
    d["contact"] = e.contact;
    d["tool"] = xyz(e.tool);
    d["device"] = xyz(e.device_model);
    d["force"] = xyz(e.force_n);
    d["normal"] = xyz(e.normal);
    d["triangle"] = e.triangle;
    d["running"] = loop_->running();
    return d;
  }

  bool running() const { return loop_->running(); }

  // Stops the loops (forces to zero), paints what is left and returns the report.
  py::dict stop() {
    if (!started_ || stopped_) return report_;
    stopped_ = true;
    LoopReport r;
    {
      py::gil_scoped_release unlocked;
      loop_->stop();
      r = loop_->wait();
      paint_->step(loop_->contacts());
      paint_->finish();
      device_->close();
    }
    report_["ticks"] = r.ticks;
    report_["missed_deadlines"] = r.missed_deadlines;
    report_["events_dropped"] = r.events_dropped;
    report_["period_error_us"] = percentiles(r.period_error_us);
    report_["step_compute_us"] = percentiles(r.step_compute_us);
    report_["realtime"] = r.realtime;
    report_["realtime_note"] = r.realtime_note;
    report_["stop_reason"] = r.stop_reason;
    report_["faulted"] = r.faulted;
    report_["device"] = device_name();
    report_["strokes"] = paint_->strokes();
    report_["samples_painted"] = paint_->painted().size();
    report_["paint_latency_us"] = percentiles(paint_->latency_us());
    return report_;
  }

 private:
  std::unique_ptr<HapticDevice> open(const std::string& device, double tick_s,
                                     const std::string& firmware) {
    if (device == "sim") {
      SimulatedOptions o;
      o.tick_s = tick_s;
      auto sim = std::make_unique<SimulatedDevice>(std::vector<Waypoint>{Waypoint{}}, o);
      simulated_ = sim.get();
      return sim;
    }
    if (device == "falcon") {
      if (firmware.empty()) {
        throw DeviceError(
            "the Falcon needs its firmware: give your own copy (Shotpaint cannot ship it)");
      }
      FalconOptions o;
      o.firmware_path = firmware;
      o.tick_period_s = tick_s;
      return std::make_unique<FalconDevice>(
          LibusbTransport::open(kFalconVendorId, kFalconProductId, 0, 0x81, 0x02, false), o);
    }
    if (device == "spacemouse") return SpaceMouseDevice::open(tick_s);
    if (device == "openhaptics") {
      OpenHapticsOptions o;
      o.tick_period_s = tick_s;
      if (const char* lib = std::getenv("SHOTPAINT_OPENHAPTICS_LIB")) o.library_path = lib;
      return std::make_unique<OpenHapticsDevice>(o);
    }
    throw InvalidInputError("device: \"" + device +
                            "\" is none of sim, falcon, spacemouse, openhaptics");
  }

  PaintedMesh& painting_;
  std::unique_ptr<HapticDevice> device_;
  SimulatedDevice* simulated_ = nullptr;
  WorkspaceMapping mapping_;
  std::unique_ptr<ProxyRenderer> renderer_;
  std::unique_ptr<SurfaceContact> contact_;
  std::unique_ptr<HapticLoop> loop_;
  std::unique_ptr<PaintLoop> paint_;
  bool started_ = false, stopped_ = false;
  py::dict report_;
};

}  // namespace

void bind_haptics(py::module_& m) {
  // Absent, busy or unplugged devices: a shotpaint.Error the GUI can tell apart.
  static PyObject* device_error =
      PyErr_NewException("_shotpaint.DeviceError",
                         py::make_tuple(m.attr("Error"), py::handle(PyExc_OSError)).ptr(), nullptr);
  m.add_object("DeviceError", py::handle(device_error));
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const haptics::DeviceError& e) {
      PyErr_SetString(device_error, e.what());
    }
  });
  py::class_<HapticSession>(m, "HapticSession")
      .def(py::init<PaintedMesh&, const std::string&, double, int, double, double, double, bool,
                    const std::string&>(),
           py::arg("painting"), py::arg("device"), py::arg("radius"), py::arg("material"),
           py::arg("zoom"), py::arg("rate_hz"), py::arg("watchdog_ms"), py::arg("realtime"),
           py::arg("firmware"), py::keep_alive<1, 2>())
      .def_property_readonly("device_name", &HapticSession::device_name)
      .def_property_readonly("running", &HapticSession::running)
      .def("start", &HapticSession::start)
      .def(
          "move_to",
          [](HapticSession& s, double x, double y, double z, bool paint) {
            s.move_to(Vec3(x, y, z), paint);
          },
          py::arg("x"), py::arg("y"), py::arg("z"), py::arg("paint"))
      .def("paint_step", &HapticSession::paint_step)
      .def("state", &HapticSession::state)
      .def("stop", &HapticSession::stop);
}

}  // namespace shotpaint::python
