// Pieces the writing subcommands share: outputs staged under hidden names and
// renamed into place together, and stage names on a terminal.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "shotpaint/geometry/errors.h"

namespace shotpaint::cli {

namespace fs = std::filesystem;

// Every output is written under a hidden name beside its target and renamed
// into place only once all of them have been written: a failure in any one
// leaves no new file and replaces no existing one.
class StagedOutputs {
 public:
  using Writer = std::function<void(const fs::path&)>;

  // Checks now, before any work, that `target` can be written.
  void add(const std::string& option, const fs::path& target, Writer write) {
    if (target.empty()) throw InvalidInputError(option + ": the file name is empty");
    if (target == "-") {
      throw InvalidInputError(option +
                              ": writing to standard output is not supported; name a file");
    }
    std::error_code ec;
    const fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path();
    if (!fs::is_directory(folder, ec)) {
      throw IoError(target.string() + ": folder " + folder.string() + " does not exist");
    }
    if (::access(folder.c_str(), W_OK | X_OK) != 0) {
      throw IoError(target.string() + ": folder " + folder.string() + " is not writable");
    }
    if (fs::is_directory(target, ec)) throw IoError(target.string() + ": is a folder");
    const long name_max = ::pathconf(folder.c_str(), _PC_NAME_MAX);
    if (name_max > 0 && target.filename().string().size() > static_cast<std::size_t>(name_max)) {
      throw IoError(target.string() + ": the file name is longer than " + std::to_string(name_max) +
                    " bytes");
    }
    const fs::path canonical = fs::weakly_canonical(fs::absolute(target), ec);
    for (const Entry& e : entries_) {
      if (e.canonical == canonical) {
        throw InvalidInputError(option + " " + target.string() + ": also given to " + e.option);
      }
    }
    // Short, so that a target name near the length limit cannot make it too long.
    const fs::path staging = folder / (".shotpaint-" + std::to_string(::getpid()) + "-" +
                                       std::to_string(entries_.size()) + ".partial");
    entries_.push_back({option, target, canonical, staging, std::move(write), false, false});
  }

  // Refuses an output that would replace `input`, which is still being read from.
  void check_not(const fs::path& input) const {
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(fs::absolute(input), ec);
    for (const Entry& e : entries_) {
      if (e.canonical == canonical) {
        throw InvalidInputError(e.option + " " + e.target.string() + ": would overwrite the input");
      }
    }
  }

  void commit() {
    for (Entry& e : entries_) {
      try {
        e.write(e.staging);
      } catch (const Error& error) {
        rethrow_naming(error, e);
      }
      e.staged = true;
    }
    for (Entry& e : entries_) {
      std::error_code ec;
      fs::rename(e.staging, e.target, ec);
      if (ec) throw IoError(e.target.string() + ": cannot write: " + ec.message());
      e.staged = false;
      e.placed = true;
    }
    entries_.clear();
  }

  std::vector<std::string> targets() const {
    std::vector<std::string> out;
    for (const Entry& e : entries_) out.push_back(e.target.string());
    return out;
  }

  // Whatever an interrupted commit left: staged files, and outputs already
  // renamed into place by this run.
  ~StagedOutputs() {
    std::error_code ec;
    for (const Entry& e : entries_) {
      if (e.staged) fs::remove(e.staging, ec);
      if (e.placed) fs::remove(e.target, ec);
    }
  }

 private:
  struct Entry {
    std::string option;
    fs::path target, canonical, staging;
    Writer write;
    bool staged, placed;
  };

  // The writers name the file they were given (or their own temporary beside
  // it, whose name contains it); the user knows the target.
  [[noreturn]] static void rethrow_naming(const Error& error, const Entry& e) {
    std::string message = error.what();
    const std::string from = e.staging.filename().string(), to = e.target.filename().string();
    for (std::size_t at = message.find(from); at != std::string::npos;
         at = message.find(from, at + to.size())) {
      message.replace(at, from.size(), to);
    }
    if (dynamic_cast<const InvalidInputError*>(&error)) throw InvalidInputError(message);
    if (dynamic_cast<const TopologyError*>(&error)) throw TopologyError(message);
    throw IoError(message);
  }

  std::vector<Entry> entries_;
};

// Stage names on stderr when it is a terminal, as `paint` shows its strokes.
class Progress {
 public:
  explicit Progress(std::string command)
      : command_(std::move(command)), tty_(::isatty(STDERR_FILENO)) {}
  void stage(const std::string& what) {
    if (!tty_) return;
    std::fprintf(stderr, "\r%s: %-50s", command_.c_str(), what.c_str());
    std::fflush(stderr);
    shown_ = true;
  }
  void done() {
    if (shown_) std::fprintf(stderr, "\r%-70s\r", "");
    shown_ = false;
  }
  ~Progress() { done(); }

 private:
  std::string command_;
  bool tty_;
  bool shown_ = false;
};

}  // namespace shotpaint::cli
