// `shotpaint haptics list` and `shotpaint haptics run`: the force loop and
// the paint loop on a model, with a real device when one is plugged in and
// the simulated one otherwise.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>

#include "cli_support.h"
#include "commands.h"
#include "shotpaint/geometry/io/painted_3mf.h"
#include "shotpaint/geometry/io/stroke_file.h"
#include "shotpaint/haptics/falcon_device.h"
#include "shotpaint/haptics/haptic_loop.h"
#include "shotpaint/haptics/libusb_transport.h"
#include "shotpaint/haptics/openhaptics_device.h"
#include "shotpaint/haptics/paint_loop.h"
#include "shotpaint/haptics/proxy_renderer.h"
#include "shotpaint/haptics/session_file.h"
#include "shotpaint/haptics/simulated_device.h"
#include "shotpaint/haptics/spacemouse.h"
#include "shotpaint/haptics/stylus_paths.h"
#include "shotpaint/haptics/surface_contact.h"
#include "staged_outputs.h"

namespace shotpaint::cli {
namespace {

namespace fs = std::filesystem;
using namespace shotpaint::haptics;

// The OpenHaptics runtime (Touch, Phantom) is the vendor's; it is looked for
// at run time and never linked. SHOTPAINT_OPENHAPTICS_LIB points at it when
// it is not where the dynamic linker looks.
std::string openhaptics_library() {
  const char* path = std::getenv("SHOTPAINT_OPENHAPTICS_LIB");
  return path != nullptr && *path != '\0' ? path : "libHD.so";
}

bool openhaptics_present() { return openhaptics_runtime_present(openhaptics_library()); }

// What the runtime reports of its device, in one line.
std::string describe_openhaptics() {
  const std::string library = openhaptics_library();
  if (!openhaptics_present()) {
    return library +
           " not found: the OpenHaptics runtime is not installed (or set SHOTPAINT_OPENHAPTICS_LIB "
           "to its libHD.so)";
  }
  try {
    OpenHapticsOptions o;
    o.library_path = library;
    OpenHapticsDevice device(o);
    const DeviceCapabilities& c = device.capabilities();
    std::string line = c.name + ": max force " + number(c.max_force_n) + " N, stiffness " +
                       number(c.max_stiffness_n_per_m) + " N/m, damping " +
                       number(c.max_damping_ns_per_m) + " N s/m, workspace radius " +
                       number(c.workspace_radius_m) + " m, " + std::to_string(c.buttons) +
                       " buttons (runtime " + library + ")";
    if (device.calibration() == OpenHapticsCalibration::kNeedsManualInput) {
      line += "; needs calibrating: put the stylus in its inkwell";
    }
    device.close();
    return line;
  } catch (const DeviceError& e) {
    return library + " found (3D Systems Touch / Phantom), but no device opened: " + e.what();
  }
}

void run_list() {
  std::cout << "simulated    always available: a hand model following a scripted path, a "
               "recorded session, or the mouse\n";
  std::string reason;
  const std::vector<UsbDeviceInfo> found = list_known_devices(&reason);
  if (!reason.empty()) std::cout << "USB          not searched: " << reason << "\n";
  for (const UsbDeviceInfo& d : found)
    std::cout << "USB          " << describe_usb_device(d) << "\n";
  if (reason.empty() && found.empty()) {
    std::cout << "USB          no Novint Falcon or SpaceMouse plugged in\n";
  }
  std::cout << "openhaptics  " << describe_openhaptics() << "\n";
}

struct RunArgs {
  std::string model, device = "sim", firmware, record, replay, report, output;
  std::string duration = "3", radius, material = "1", watchdog = "5", rate = "1000", zoom = "1";
  bool no_realtime = false;
};

double positive_number(const std::string& option, const std::string& text) {
  const double x = parse_number(option, text);
  if (!(x > 0.0) || !std::isfinite(x)) {
    throw InvalidInputError(option + ": must be a positive number, got " + text);
  }
  return x;
}

// The model fitted into a device's workspace, at `zoom`.
WorkspaceMapping mapping_for(const TriangleMesh& mesh, const DeviceCapabilities& caps,
                             double zoom) {
  WorkspaceMapping m = fit_workspace(
      bounding_box(mesh), caps.workspace_radius_m > 0.0 ? caps.workspace_radius_m : 0.04);
  m.zoom = zoom;
  return m;
}

// The device asked for, or the simulated one with a message when it cannot
// be had (absent, busy, no firmware).
std::unique_ptr<HapticDevice> open_device(const RunArgs& a, double tick_s,
                                          const TriangleBvh& surface, double zoom, double radius,
                                          double stroke_s) {
  if (a.device != "sim" && a.device != "falcon" && a.device != "spacemouse" &&
      a.device != "openhaptics") {
    throw InvalidInputError("--device: \"" + a.device +
                            "\" is none of sim, falcon, spacemouse, openhaptics");
  }
  try {
    if (a.device == "falcon") {
      if (a.firmware.empty()) {
        throw DeviceError(
            "the Falcon needs its firmware: give --firmware with your own copy "
            "(Shotpaint cannot ship it)");
      }
      FalconOptions o;
      o.firmware_path = a.firmware;
      o.tick_period_s = tick_s;
      return std::make_unique<FalconDevice>(
          LibusbTransport::open(kFalconVendorId, kFalconProductId, 0, 0x81, 0x02, false), o);
    }
    if (a.device == "spacemouse") return SpaceMouseDevice::open(tick_s);
    if (a.device == "openhaptics") {
      OpenHapticsOptions o;
      o.library_path = openhaptics_library();
      o.tick_period_s = tick_s;
      // The servo thread may be silent as long as the loop's own watchdog allows.
      o.stall_timeout_ms =
          std::max(o.stall_timeout_ms, positive_number("--watchdog-ms", a.watchdog));
      return std::make_unique<OpenHapticsDevice>(o);
    }
  } catch (const DeviceError& e) {
    std::cerr << "haptics: " << a.device << ": " << e.what() << "; using the simulated device\n";
  }
  SimulatedOptions o;
  o.tick_s = tick_s;
  // The path is in the device's frame: the mapping must be the one the run uses.
  const WorkspaceMapping mapping = mapping_for(surface.mesh(), o.capabilities, zoom);
  StylusPathOptions path;
  path.press_depth = 0.5 * radius;
  path.lift_height = 2.0 * radius;
  std::vector<Waypoint> waypoints =
      a.replay.empty() ? stroke_across_top(surface, mapping, stroke_s, path)
                       : replay_path(read_strokes_jsonl(a.replay), surface, mapping, path);
  return std::make_unique<SimulatedDevice>(std::move(waypoints), o);
}

nlohmann::json percentiles_json(const Percentiles& p) {
  return {{"p50", p.p50}, {"p99", p.p99}, {"p999", p.p999}, {"max", p.max}};
}

void run_haptics(const RunArgs& a) {
  const double duration = positive_number("--duration", a.duration);
  const double rate = positive_number("--rate", a.rate);
  const double watchdog = positive_number("--watchdog-ms", a.watchdog);
  const double zoom = positive_number("--zoom", a.zoom);
  const double material_number = parse_number("--material", a.material);
  if (!(material_number >= 1 && material_number < kMaterialCount) ||
      material_number != std::floor(material_number)) {
    throw InvalidInputError("--material: must be a paint, 1.." +
                            std::to_string(kMaterialCount - 1) + ", got " + a.material);
  }
  StagedOutputs outputs;
  LoadedPart part;
  std::vector<PaintedSample> painted;
  nlohmann::json report;
  if (!a.output.empty()) {
    outputs.add("-o", a.output, [&](const fs::path& p) {
      write_painted_3mf(p, part.mesh->forest(), part.materials);
    });
  }
  if (!a.record.empty()) {
    outputs.add("--record", a.record, [&](const fs::path& p) { write_session_jsonl(p, painted); });
  }
  if (!a.report.empty()) {
    outputs.add("--report", a.report,
                [&](const fs::path& p) { write_text_file(p, report.dump(2) + "\n"); });
  }
  outputs.check_not(a.model);
  if (!a.replay.empty()) outputs.check_not(a.replay);

  part = load_part(a.model, BrushOptions{});
  const TriangleMesh& mesh = part.mesh->base();
  const double diagonal = part.mesh->diagonal();
  const double radius = a.radius.empty() ? 0.02 * diagonal : positive_number("--radius", a.radius);
  const double tick_s = 1.0 / rate;

  std::unique_ptr<HapticDevice> device =
      open_device(a, tick_s, part.mesh->surface(), zoom, radius, std::max(0.1, duration - 1.0));
  const DeviceCapabilities& caps = device->capabilities();
  const WorkspaceMapping mapping = mapping_for(mesh, caps, zoom);

  ProxyOptions proxy;
  // Half the device's stiffness: firm, and well inside what it can render stably.
  proxy.stiffness = mapping.stiffness_per_unit(
      0.5 * (caps.max_stiffness_n_per_m > 0 ? caps.max_stiffness_n_per_m : 1000.0));
  proxy.damping = mapping.damping_per_unit(0.1 * caps.max_damping_ns_per_m);
  ProxyRenderer renderer(mesh, proxy);  // its own BVH, with oriented bounds
  SurfaceContact contact(renderer, mapping);

  LoopOptions loop_options;
  loop_options.rate_hz = rate;
  loop_options.realtime = !a.no_realtime;
  loop_options.watchdog_ms = watchdog;
  loop_options.duration_s = duration;
  PaintLoopOptions paint_options;
  paint_options.radius = radius;
  paint_options.material = Material(material_number);
  PaintLoop paint(*part.mesh, paint_options);

  std::cout << "haptics: " << caps.name << " on " << a.model << " (" << mesh.triangles.size()
            << " triangles), " << rate << " Hz for " << duration << " s, brush radius "
            << number(radius) << "\n";
  HapticLoop loop(*device, contact, loop_options);
  Progress progress("haptics");
  loop.start();
  // The paint loop: about 30 Hz on this thread.
  const auto frame = std::chrono::microseconds(33333);
  auto next = std::chrono::steady_clock::now();
  while (loop.running()) {
    next += frame;
    std::this_thread::sleep_until(next);
    paint.step(loop.contacts());
    const ContactEvent& now = loop.display().read();
    char line[120];
    std::snprintf(line, sizeof line, "%5.1f s  %s  force %.2f N  %zu samples painted", now.t_s,
                  now.contact ? "touching" : "free    ", now.force_n.norm(),
                  paint.painted().size());
    progress.stage(line);
  }
  const LoopReport r = loop.wait();
  paint.step(loop.contacts());
  paint.finish();
  progress.done();
  device->close();
  painted = paint.painted();

  report = {{"ticks", r.ticks},
            {"missed_deadlines", r.missed_deadlines},
            {"period_error_us", percentiles_json(r.period_error_us)},
            {"step_compute_us", percentiles_json(r.step_compute_us)},
            {"realtime", r.realtime},
            {"realtime_note", r.realtime_note},
            {"stop_reason", r.stop_reason},
            {"faulted", r.faulted},
            {"events_dropped", r.events_dropped},
            {"device", caps.name},
            {"strokes", paint.strokes()},
            {"samples_painted", painted.size()},
            {"paint_latency_us", percentiles_json(paint.latency_us())}};
  outputs.commit();

  std::printf("  %zu ticks, %zu missed deadlines; real-time priority: %s\n", r.ticks,
              r.missed_deadlines, r.realtime ? "yes" : ("no (" + r.realtime_note + ")").c_str());
  std::printf("  period error (us): p50 %.1f  p99 %.1f  p99.9 %.1f  max %.1f\n",
              r.period_error_us.p50, r.period_error_us.p99, r.period_error_us.p999,
              r.period_error_us.max);
  std::printf("  step compute (us): p50 %.1f  p99 %.1f  p99.9 %.1f  max %.1f\n",
              r.step_compute_us.p50, r.step_compute_us.p99, r.step_compute_us.p999,
              r.step_compute_us.max);
  std::printf("  painted %zu samples in %zu strokes; contact to paint in the kernel p50 %.1f ms\n",
              painted.size(), paint.strokes(), 1e-3 * paint.latency_us().p50);
  std::printf("  stopped: %s\n", r.stop_reason.c_str());
  if (r.faulted) {
    throw DeviceError("the force loop stopped early (" + r.stop_reason +
                      "); what was painted until then is saved");
  }
}

}  // namespace

void add_haptics_command(CLI::App& app) {
  CLI::App* cmd =
      app.add_subcommand("haptics", "Paint with a force-feedback device (or the simulated one)");
  cmd->require_subcommand(1);
  cmd->add_subcommand("list", "The devices found, and what each can do")->callback(run_list);
  auto args = std::make_shared<RunArgs>();
  CLI::App* run =
      cmd->add_subcommand("run", "Run the 1 kHz force loop and the paint loop on a model");
  run->add_option("model", args->model, "Mesh to paint (STL, OBJ, PLY, OFF, 3MF)")->required();
  run->add_option("--device", args->device, "sim, falcon, spacemouse or openhaptics")
      ->capture_default_str();
  run->add_option("--firmware", args->firmware,
                  "The Falcon's firmware: your own copy (never bundled)");
  run->add_option("--replay", args->replay,
                  "With the simulated device: play back a recorded session");
  run->add_option("--record", args->record,
                  "Write what was painted as a session (strokes with forces and buttons)");
  run->add_option("-o,--output", args->output, "Write the painted model (.3mf)");
  run->add_option("--duration", args->duration, "Seconds to run")->capture_default_str();
  run->add_option("--radius", args->radius,
                  "Brush radius, model units (default 2% of the model's size)");
  run->add_option("--material", args->material, "Paint material, 1..15")->capture_default_str();
  run->add_option("--rate", args->rate, "Force loop rate, Hz")->capture_default_str();
  run->add_option("--zoom", args->zoom,
                  "Zoom in on the model: hand motion scaled down and the surface's stiffness up "
                  "by this factor")
      ->capture_default_str();
  run->add_option("--watchdog-ms", args->watchdog,
                  "Stop (zero force) when a tick is later than this")
      ->capture_default_str();
  run->add_flag("--no-realtime", args->no_realtime, "Do not ask for real-time priority");
  run->add_option("--report", args->report, "Write the timing summary as JSON");
  run->callback([args] { run_haptics(*args); });
}

}  // namespace shotpaint::cli
