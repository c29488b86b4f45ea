#include "shotpaint/export/split/split_options.h"

#include <cmath>
#include <cstdio>
#include <optional>
#include <string_view>
#include <vector>

#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

constexpr SplitMode kModes[] = {SplitMode::kSkin, SplitMode::kCut};
constexpr CutSurface kSurfaces[] = {CutSurface::kAuto, CutSurface::kSweep, CutSurface::kSpan};

std::string number(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

std::string vector_text(const Vec3& v) {
  return "(" + number(v.x()) + ", " + number(v.y()) + ", " + number(v.z()) + ")";
}

// The names of all the values of an option, in order.
template <class E, std::size_t N>
std::vector<std::string> names_of(const E (&all)[N], std::string (*name)(E)) {
  std::vector<std::string> names;
  for (E e : all) names.push_back(name(e));
  return names;
}

// The value of an option named `text`, if one is.
template <class E, std::size_t N>
std::optional<E> value_named(const E (&all)[N], std::string (*name)(E), std::string_view text) {
  for (E e : all) {
    if (text == name(e)) return e;
  }
  return std::nullopt;
}

}  // namespace

std::string split_mode_name(SplitMode mode) {
  switch (mode) {
    case SplitMode::kSkin:
      return "skin";
    case SplitMode::kCut:
      return "cut";
  }
  throw InvalidInputError("unknown split mode " + std::to_string(static_cast<int>(mode)));
}

std::vector<std::string> split_mode_names() { return names_of(kModes, split_mode_name); }

SplitMode parse_split_mode(std::string_view text, const std::string& what) {
  if (const auto m = value_named(kModes, split_mode_name, text)) return *m;
  throw InvalidInputError(what + ": \"" + std::string(text) + "\" is neither skin nor cut");
}

std::string cut_surface_name(CutSurface surface) {
  switch (surface) {
    case CutSurface::kAuto:
      return "auto";
    case CutSurface::kSweep:
      return "sweep";
    case CutSurface::kSpan:
      return "span";
  }
  throw InvalidInputError("unknown cut surface " + std::to_string(static_cast<int>(surface)));
}

std::vector<std::string> cut_surface_names() { return names_of(kSurfaces, cut_surface_name); }

CutSurface parse_cut_surface(std::string_view text, const std::string& what) {
  if (const auto s = value_named(kSurfaces, cut_surface_name, text)) return *s;
  std::string all;
  for (const std::string& name : cut_surface_names()) all += (all.empty() ? "" : ", ") + name;
  throw InvalidInputError(what + ": \"" + std::string(text) + "\" is not one of " + all);
}

void check_thickness(double thickness, const std::string& what) {
  if (!(thickness > 0.0) || !std::isfinite(thickness)) {
    throw InvalidInputError(what + ": the skin thickness must be a positive, finite length, got " +
                            number(thickness));
  }
}

void check_skin_fits(double thickness, const Box3& part, const std::string& what) {
  const double smallest = (part.max - part.min).minCoeff();
  if (!(thickness < smallest)) {
    throw InvalidInputError(what + ": a skin " + number(thickness) +
                            " thick does not fit in the part: the skin thickness must be less "
                            "than the part's smallest extent, " +
                            number(smallest));
  }
}

Vec3 user_direction(const Vec3& direction, const std::string& what) {
  if (!direction.allFinite() || !(direction.norm() > 0.0)) {
    throw InvalidInputError(what + ": " + vector_text(direction) +
                            " is not a direction (three finite numbers, not all zero)");
  }
  return direction.normalized();
}

void check_split_options(const SplitOptions& options, const Box3& part, const std::string& what) {
  split_mode_name(options.mode);  // throws for a value outside the enum
  cut_surface_name(options.surface);
  check_thickness(options.thickness, what);
  if (options.mode == SplitMode::kSkin) check_skin_fits(options.thickness, part, what);
  if (!options.direction.allFinite()) {
    throw InvalidInputError(what + ": the cut direction " + vector_text(options.direction) +
                            " is not finite");
  }
}

void report_step(const SplitOptions& options, const std::string& name) {
  if (options.on_step) options.on_step(name);
}

}  // namespace shotpaint
