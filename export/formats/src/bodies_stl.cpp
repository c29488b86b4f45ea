#include "shotpaint/export/formats/bodies_stl.h"

#include <cctype>
#include <string>
#include <system_error>

#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/mesh_io.h"

namespace shotpaint {
namespace {

namespace fs = std::filesystem;

// Long enough for any real material or body name, short enough that the file
// name stays far below the 255-byte limit of common file systems.
constexpr std::size_t kMaxNameLength = 64;

// Only characters every file system and shell takes as they are, so a name
// like "grip/../x" can never leave the folder. Runs of anything else become
// one '_'.
std::string file_stem(const std::string& name) {
  std::string out;
  for (const char c : name) {
    const bool keep = std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_';
    if (keep) {
      out += c;
    } else if (!out.empty() && out.back() != '_') {
      out += '_';
    }
    if (out.size() >= kMaxNameLength) break;
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  return out.empty() ? "body" : out;
}

// The folders create_directories would make for `folder`, outermost first, so
// a failed call can take them away again.
std::vector<fs::path> missing_folders(const fs::path& folder) {
  std::vector<fs::path> missing;
  std::error_code ec;
  for (fs::path p = folder; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    missing.insert(missing.begin(), p);
    if (p == p.parent_path()) break;
  }
  return missing;
}

void remove_quietly(const std::vector<fs::path>& written, const std::vector<fs::path>& created) {
  std::error_code ec;
  for (const fs::path& p : written) fs::remove(p, ec);
  // Innermost first; fs::remove leaves a folder that is not empty alone.
  for (auto it = created.rbegin(); it != created.rend(); ++it) fs::remove(*it, ec);
}

}  // namespace

std::vector<fs::path> write_bodies_stl(const fs::path& folder,
                                       const std::vector<MeshBody>& bodies) {
  if (bodies.empty()) throw InvalidInputError(folder.string() + ": no bodies to write");
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    if (bodies[i].mesh.triangles.empty()) {
      throw InvalidInputError("body " + std::to_string(i) + " \"" + bodies[i].name +
                              "\" has no triangles");
    }
  }
  const std::vector<fs::path> created = missing_folders(folder);
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec || !fs::is_directory(folder, ec)) {
    remove_quietly({}, created);
    throw IoError(folder.string() + ": cannot create the folder: " +
                  (ec ? ec.message() : std::string("a file is in the way")));
  }
  std::vector<fs::path> written;
  try {
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const fs::path path = folder / (std::to_string(i) + "_" + file_stem(bodies[i].name) + ".stl");
      write_stl(path, bodies[i].mesh);
      written.push_back(path);
    }
  } catch (...) {
    remove_quietly(written, created);
    throw;
  }
  return written;
}

}  // namespace shotpaint
