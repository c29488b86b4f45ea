// Shared by the JSON readers of io/ (stroke files, materials files).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace shotpaint {

// nlohmann's message starts with an exception tag and its own "line 1,
// column N" position; this keeps only the description after it.
inline std::string json_error_detail(const nlohmann::json::parse_error& error) {
  const std::string message = error.what();
  const std::size_t colon = message.find(": ", message.find("parse error"));
  return colon == std::string::npos ? message : message.substr(colon + 2);
}

}  // namespace shotpaint
