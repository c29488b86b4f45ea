// What `split` and `demo` print and write about a split: a clock that names
// each step as it starts (on the terminal) and keeps its time for the
// report, the report's JSON, and the bodies in words.
#pragma once

#include <chrono>
#include <functional>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "shotpaint/export/split/split_report.h"
#include "staged_outputs.h"

namespace shotpaint::cli {

// begin(name) ends the step before (recording its seconds in `steps`) and
// starts `name`; begin("") ends the last one. Step names show on stderr when
// it is a terminal; with `lines`, every finished step is also printed on
// stdout with its time, for logs.
class StepClock {
 public:
  StepClock(nlohmann::json& steps, std::string command, bool lines = false);
  void begin(const std::string& name);

 private:
  using Clock = std::chrono::steady_clock;
  nlohmann::json& steps_;
  Progress progress_;
  bool lines_;
  std::string current_;
  Clock::time_point started_ = Clock::now();
};

// The report: every body (name, material, volume, valid, closed), the skin
// thicknesses measured, the volume checks and the step timings.
nlohmann::json report_json(const SplitReport& report, const std::vector<SkinThickness>& thickness,
                           const nlohmann::json& steps);

// Adds the report, made when the outputs are written, to `outputs`.
void add_report(StagedOutputs& outputs, const std::string& path,
                const std::function<nlohmann::json()>& make);

// The bodies and the checks, as `split` and `demo` print them: each body
// with its material, volume and state (`valid_word`: what a sound body is,
// e.g. "valid"), the skins' thickness, the volume sum and the overlap.
void print_bodies(std::ostream& out, const SplitReport& report,
                  const std::vector<SkinThickness>& thickness, const std::string& valid_word);

}  // namespace shotpaint::cli
