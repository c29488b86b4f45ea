#include "shotpaint/geometry/io/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <string>
#include <system_error>

#include "shotpaint/geometry/errors.h"

namespace shotpaint {

void write_file_atomically(const std::filesystem::path& target,
                           const std::function<void(const std::filesystem::path&)>& write) {
  namespace fs = std::filesystem;
  const fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    throw IoError(target.string() + ": folder " + folder.string() + " does not exist");
  }
  static std::atomic<unsigned> counter{0};
  const fs::path temporary =
      folder / ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()) + "_" +
                std::to_string(counter++));
  try {
    write(temporary);
  } catch (...) {
    fs::remove(temporary, ec);
    throw;
  }
  fs::rename(temporary, target, ec);
  if (ec) {
    fs::remove(temporary, ec);
    throw IoError(target.string() + ": cannot write: " + ec.message());
  }
}

void write_bytes_atomically(const std::filesystem::path& target, std::string_view bytes) {
  write_file_atomically(target, [&](const std::filesystem::path& temporary) {
    std::ofstream out(temporary, std::ios::binary);
    if (!out) throw IoError(target.string() + ": cannot open for writing");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) throw IoError(target.string() + ": cannot write");
  });
}

}  // namespace shotpaint
