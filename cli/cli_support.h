// Pieces shared by the shotpaint subcommands: loading a part (plain mesh or
// painted 3MF), painting a stroke session with progress, and the summary.
#pragma once

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "shotpaint/geometry/io/stroke_file.h"
#include "shotpaint/geometry/materials.h"
#include "shotpaint/geometry/paint/painted_mesh.h"

namespace shotpaint::cli {

struct LoadedPart {
  std::unique_ptr<PaintedMesh> mesh;
  MaterialTable materials;
  std::size_t resampled_trees = 0;  // painting from another program, resampled
};

// Reads any supported mesh; a 3MF brings its painting and materials along.
LoadedPart load_part(const std::filesystem::path& path, const BrushOptions& options);

struct SessionStats {
  std::size_t strokes = 0;
  std::size_t samples = 0;
  std::size_t samples_in_contact = 0;
};

// Paints every stroke; shows progress on stderr when it is a terminal. A
// sample the kernel rejects is reported with `source` and its line.
SessionStats paint_session(PaintedMesh& mesh, const std::vector<Stroke>& strokes,
                           const std::string& source = "strokes");

// The JSON report used by `info --json` and printed in words by the others.
nlohmann::json describe(const PaintedMesh& mesh, const MaterialTable& materials);
void print_summary(std::ostream& out, const nlohmann::json& report);

// An option's value as a number; throws InvalidInputError naming the option.
double parse_number(const std::string& option, const std::string& text);

// A file name's extension in lower case, with its dot (".step").
std::string lower_extension(const std::filesystem::path& p);

// Writes `text` to `path` atomically; IoError when it cannot.
void write_text_file(const std::filesystem::path& path, const std::string& text);

// A number for summaries: 4 significant digits.
std::string number(double value);

}  // namespace shotpaint::cli
