#include "shotpaint/export/render/render_png.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "shotpaint/export/render/pov_scene.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/atomic_file.h"

extern char** environ;

namespace shotpaint {
namespace {

namespace fs = std::filesystem;

bool finite(const Vec3& v) { return v.allFinite(); }

void validate(const std::vector<RenderMesh>& meshes, const RenderOptions& options) {
  const auto check_size = [](int value, const char* field) {
    if (value < 16 || value > 8192) {
      throw InvalidInputError(std::string("RenderOptions.") + field + " = " +
                              std::to_string(value) + ": must be 16..8192 pixels");
    }
  };
  check_size(options.width, "width");
  check_size(options.height, "height");
  if (!finite(options.view_direction) || options.view_direction.norm() == 0.0) {
    throw InvalidInputError("RenderOptions.view_direction: must be finite and non-zero");
  }
  if (!finite(options.up) || options.up.norm() == 0.0) {
    throw InvalidInputError("RenderOptions.up: must be finite and non-zero");
  }
  if (options.view_direction.normalized().cross(options.up.normalized()).norm() < 1e-6) {
    throw InvalidInputError("RenderOptions.up: parallel to view_direction");
  }
  if (!std::isfinite(options.crease_angle_deg) || options.crease_angle_deg < 0.0 ||
      options.crease_angle_deg > 180.0) {
    throw InvalidInputError(
        "RenderOptions.crease_angle_deg = " + std::to_string(options.crease_angle_deg) +
        ": must be 0..180 degrees (0 shades flat)");
  }
  std::size_t triangles = 0;
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const RenderMesh& mesh = meshes[m];
    const std::string name = "meshes[" + std::to_string(m) + "]";
    if (!mesh.face_rgb.empty() && mesh.face_rgb.size() != mesh.mesh.triangles.size()) {
      throw InvalidInputError(name + ".face_rgb: " + std::to_string(mesh.face_rgb.size()) +
                              " colours for " + std::to_string(mesh.mesh.triangles.size()) +
                              " triangles (give one per triangle or none)");
    }
    if (!finite(mesh.offset)) throw InvalidInputError(name + ".offset: not finite");
    for (std::size_t v = 0; v < mesh.mesh.positions.size(); ++v) {
      if (!finite(mesh.mesh.positions[v])) {
        throw InvalidInputError(name + ".mesh.positions[" + std::to_string(v) + "]: not finite");
      }
    }
    triangles += mesh.mesh.triangles.size();
  }
  if (triangles == 0) throw InvalidInputError("meshes: no triangle to render");
}

// The `povray` that execvp would run, searched the same way (empty entries,
// which would mean the working folder, are skipped).
std::optional<fs::path> find_povray() {
  const char* path = std::getenv("PATH");
  std::stringstream entries(path != nullptr ? path : "/usr/local/bin:/usr/bin:/bin");
  std::string folder;
  while (std::getline(entries, folder, ':')) {
    if (folder.empty()) continue;
    const fs::path candidate = fs::path(folder) / "povray";
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec) && ::access(candidate.c_str(), X_OK) == 0) {
      return candidate;
    }
  }
  return std::nullopt;
}

// A new, empty folder of ours under the system's temporary folder, removed
// (with everything in it) when this goes out of scope.
class ScratchFolder {
 public:
  ScratchFolder() {
    static std::atomic<unsigned> counter{0};
    std::random_device random;
    std::error_code ec;
    const fs::path base = fs::temp_directory_path(ec);
    if (ec) throw IoError("no temporary folder for povray: " + ec.message());
    for (int attempt = 0; attempt < 100; ++attempt) {
      const fs::path candidate =
          base / ("shotpaint-render-" + std::to_string(::getpid()) + "-" +
                  std::to_string(counter++) + "-" + std::to_string(random()));
      if (fs::create_directory(candidate, ec)) {
        path_ = candidate;
        return;
      }
      if (ec)
        throw IoError(candidate.string() + ": cannot create a folder for povray: " + ec.message());
    }
    throw IoError(base.string() + ": cannot create a unique folder for povray");
  }
  ~ScratchFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

void write_scene_file(const fs::path& file, const std::vector<RenderMesh>& meshes,
                      const RenderOptions& options) {
  std::ofstream out(file, std::ios::binary);
  if (!out) throw IoError(file.string() + ": cannot write the POV-Ray scene");
  write_pov_scene(out, meshes, options);
  out.close();
  if (!out) throw IoError(file.string() + ": cannot write the POV-Ray scene");
}

// The line of povray's log that says best what went wrong: its last "...Error:"
// line (parse and render errors), else the last line saying "error", else
// the last line at all. POV-Ray wraps long messages at 80 columns and starts
// the continuation with one space; those pieces are joined again.
std::string last_error_line(const fs::path& log) {
  std::ifstream in(log);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (line.empty()) continue;
    const bool continued = line.size() > 1 && line[0] == ' ' && line[1] != ' ';
    if (continued && !lines.empty()) {
      lines.back() += line;
    } else {
      lines.push_back(line);
    }
  }
  std::string last_error_colon, last_error;
  for (const std::string& l : lines) {
    if (l.find("Error:") != std::string::npos) last_error_colon = l;
    std::string lower = l;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (lower.find("error") != std::string::npos) last_error = l;
  }
  if (!last_error_colon.empty()) return last_error_colon;
  if (!last_error.empty()) return last_error;
  return lines.empty() ? "(povray printed nothing)" : lines.back();
}

// Runs povray without a shell, in `folder` (its default I/O restrictions only
// allow reading and writing under the working folder), its output into `log`.
// Returns the wait status.
int run_povray(const fs::path& povray, const fs::path& folder, const fs::path& log,
               const RenderOptions& options) {
  std::vector<std::string> args = {povray.string(),
                                   "+Iscene.pov",
                                   "+Oout.png",
                                   "+FN",
                                   "+W" + std::to_string(options.width),
                                   "+H" + std::to_string(options.height),
                                   "-D",   // no display window
                                   "-P",   // no pause at the end
                                   "-V"};  // not verbose
  if (options.antialias) {
    // Adaptive, 2x2 samples where neighbours differ, no jitter: same scene,
    // same picture. Edges are smooth and a 50k-triangle part stays at ~2-3 s.
    for (const char* a : {"+A0.3", "+AM1", "+R2", "-J"}) args.push_back(a);
  } else {
    args.push_back("-A");
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addchdir_np(&actions, folder.c_str());
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, povray.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    throw IoError(povray.string() + ": cannot start povray: " + std::strerror(spawned));
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR)
      throw IoError("povray: cannot wait for it: " + std::string(std::strerror(errno)));
  }
  return status;
}

std::string describe_status(int status) {
  if (WIFEXITED(status)) return "exit status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "killed by signal " + std::to_string(WTERMSIG(status));
  return "wait status " + std::to_string(status);
}

}  // namespace

bool renderer_available() { return find_povray().has_value(); }

void render_png(const std::vector<RenderMesh>& meshes, const std::filesystem::path& png,
                const RenderOptions& options) {
  validate(meshes, options);
  const std::optional<fs::path> povray = find_povray();
  if (!povray) {
    throw IoError(png.string() +
                  ": cannot render: povray not found on PATH (Debian package povray)");
  }
  const ScratchFolder folder;
  write_scene_file(folder.path() / "scene.pov", meshes, options);
  const fs::path log = folder.path() / "povray.log";
  const fs::path picture = folder.path() / "out.png";
  const int status = run_povray(*povray, folder.path(), log, options);
  std::error_code ec;
  const bool exited_ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!exited_ok || !fs::is_regular_file(picture, ec) || fs::file_size(picture, ec) == 0) {
    throw IoError(png.string() + ": povray failed (" + describe_status(status) +
                  (exited_ok ? ", no picture written" : "") + "): " + last_error_line(log));
  }
  write_file_atomically(png, [&](const fs::path& temporary) {
    std::error_code copy_error;
    fs::copy_file(picture, temporary, fs::copy_options::overwrite_existing, copy_error);
    if (copy_error) throw IoError(png.string() + ": cannot write: " + copy_error.message());
  });
}

}  // namespace shotpaint
