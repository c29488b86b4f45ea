// Typed exceptions thrown by the Shotpaint kernel. The command line turns each
// into one line of text and a non-zero exit; the workbench shows it in the
// report view.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace shotpaint {

// Base of every error the kernel throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An argument is out of range or inconsistent (radius <= 0, unknown material, ...).
class InvalidInputError : public Error {
 public:
  using Error::Error;
};

// A file could not be opened, read or written.
class IoError : public Error {
 public:
  using Error::Error;
};

// A file's content is malformed. `where` says where: "line 12", "byte 84", ...
class ParseError : public Error {
 public:
  ParseError(const std::string& file, const std::string& where, const std::string& what)
      : Error(file + ": " + where + ": " + what), file_(file), where_(where) {}
  const std::string& file() const { return file_; }
  const std::string& where() const { return where_; }

 private:
  std::string file_;
  std::string where_;
};

// The mesh's topology does not allow the operation (non-manifold, empty, ...).
class TopologyError : public Error {
 public:
  using Error::Error;
};

}  // namespace shotpaint
