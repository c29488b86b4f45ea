// Writing output files so that a failure never leaves a half-written file:
// the content goes to a temporary beside the target, which is renamed over the
// target only when the writer returned normally.
#pragma once

#include <filesystem>
#include <functional>
#include <string_view>

namespace shotpaint {

// Calls write(temporary_path); on success renames it to `target`, on any
// exception removes the temporary and rethrows. Throws IoError when the
// target's folder does not exist or the rename fails.
void write_file_atomically(const std::filesystem::path& target,
                           const std::function<void(const std::filesystem::path&)>& write);

// The same for content already in memory: writes `bytes` as they are.
// Throws IoError naming `target` when it cannot be written.
void write_bytes_atomically(const std::filesystem::path& target, std::string_view bytes);

}  // namespace shotpaint
