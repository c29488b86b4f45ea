#include "shotpaint/haptics/session_file.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "shotpaint/geometry/io/atomic_file.h"

namespace shotpaint::haptics {

void write_session_jsonl(const std::filesystem::path& path,
                         const std::vector<PaintedSample>& samples) {
  std::string text;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const PaintedSample& p = samples[k];
    const StrokeSample& s = p.sample;
    if (!s.position.allFinite() || !std::isfinite(s.t) || !(s.radius > 0.0) ||
        !std::isfinite(s.radius) || s.material >= kMaterialCount || !p.force_n.allFinite()) {
      throw InvalidInputError("session sample " + std::to_string(k) +
                              " has a non-finite value, a radius <= 0 or an unknown material");
    }
    if (k > 0 && p.stroke < samples[k - 1].stroke) {
      throw InvalidInputError("session sample " + std::to_string(k) +
                              " goes back to an earlier stroke");
    }
    nlohmann::json line = {{"stroke", p.stroke},
                           {"t", s.t},
                           {"p", {s.position.x(), s.position.y(), s.position.z()}},
                           {"r", s.radius},
                           {"m", int(s.material)},
                           {"f", {p.force_n.x(), p.force_n.y(), p.force_n.z()}},
                           {"b", p.buttons}};
    text += line.dump() + "\n";
  }
  write_bytes_atomically(path, text);
}

}  // namespace shotpaint::haptics
