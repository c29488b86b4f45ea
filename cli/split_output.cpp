#include "split_output.h"

#include <cstdio>
#include <utility>

#include "cli_support.h"

namespace shotpaint::cli {

StepClock::StepClock(nlohmann::json& steps, std::string command, bool lines)
    : steps_(steps), progress_(std::move(command)), lines_(lines) {}

void StepClock::begin(const std::string& name) {
  const Clock::time_point now = Clock::now();
  if (!current_.empty()) {
    const double seconds = std::chrono::duration<double>(now - started_).count();
    steps_.push_back({{"step", current_}, {"seconds", seconds}});
    if (lines_) {
      progress_.done();
      std::printf("  %-44s %8.2f s\n", current_.c_str(), seconds);
      std::fflush(stdout);
    }
  }
  current_ = name;
  started_ = now;
  if (name.empty()) {
    progress_.done();
  } else {
    progress_.stage(name);
  }
}

nlohmann::json report_json(const SplitReport& r, const std::vector<SkinThickness>& skin,
                           const nlohmann::json& steps) {
  nlohmann::json bodies = nlohmann::json::array();
  for (const BodyReport& b : r.bodies) {
    bodies.push_back({{"name", b.name},
                      {"material", b.material},
                      {"material_id", b.material_id},
                      {"volume", b.volume},
                      {"valid", b.valid},
                      {"closed", b.closed}});
  }
  nlohmann::json thickness = nlohmann::json::array();
  for (const SkinThickness& t : skin) {
    thickness.push_back({{"material", t.material},
                         {"samples", t.samples},
                         {"min", t.min},
                         {"median", t.median},
                         {"max", t.max}});
  }
  return {{"bodies", bodies},
          {"skin_thickness", thickness},
          {"input_volume", r.input_volume},
          {"volume_sum_error", r.volume_sum_error},
          {"overlap_volume", r.overlap_volume},
          {"steps", steps}};
}

void add_report(StagedOutputs& outputs, const std::string& path,
                const std::function<nlohmann::json()>& make) {
  outputs.add("--report", path,
              [make](const fs::path& p) { write_text_file(p, make().dump(2) + "\n"); });
}

void print_bodies(std::ostream& out, const SplitReport& report,
                  const std::vector<SkinThickness>& thickness, const std::string& valid_word) {
  for (const BodyReport& b : report.bodies) {
    out << "  " << b.name << " [" << b.material << "]: volume " << number(b.volume)
        << (b.valid ? ", " + valid_word : ", NOT " + valid_word)
        << (b.closed ? ", closed" : ", OPEN") << "\n";
  }
  for (const SkinThickness& t : thickness) {
    out << "  " << t.material << " skin thickness over " << t.samples << " rays: " << number(t.min)
        << " to " << number(t.max) << " (median " << number(t.median) << ")\n";
  }
  out << "  volumes sum to the part's within " << number(report.volume_sum_error)
      << " (relative); bodies overlap by " << number(report.overlap_volume) << "\n";
}

}  // namespace shotpaint::cli
