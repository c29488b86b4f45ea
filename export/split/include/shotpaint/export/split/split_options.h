// How a painted part is split into bodies for multi-shot molding, whichever
// route splits it (the B-rep split, export/cad; the mesh split,
// export/mesh_split), and the checks both routes and their callers make of
// these options: one parser for the mode's name, one thickness check, one
// direction check.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint {

enum class SplitMode {
  kSkin,  // overmold: a skin of thickness t under each painted region
  kCut,   // cut-through: a cutting surface swept from each boundary curve
};

// Cut mode: the surface each painted region is cut off the part with.
enum class CutSurface {
  kAuto,   // the sweep where it cuts across the region's boundary, else the span
  kSweep,  // each closed boundary swept along a direction
  kSpan,   // a smooth surface spanning each of the region's boundary loops
};

struct SplitOptions {
  SplitMode mode = SplitMode::kSkin;
  // Skin thickness in model units: > 0, finite, thinner than the part.
  // Default 1.5 mm, a usual soft-touch overmold.
  double thickness = 1.5;
  // Cut mode: the direction each boundary is swept along; zero means each
  // region's area-weighted mean normal.
  Vec3 direction = Vec3::Zero();
  // Cut mode: the cutting surface.
  CutSurface surface = CutSurface::kAuto;
  // Progress: called with each step's name as the step starts. An exception
  // it throws (the user cancelled) stops the split and reaches the caller.
  std::function<void(const std::string&)> on_step;
};

// "skin" or "cut". Throws InvalidInputError `<what>: "<text>" is neither skin
// nor cut` for anything else.
SplitMode parse_split_mode(std::string_view text, const std::string& what = "mode");
// The mode's name as parse_split_mode reads it.
std::string split_mode_name(SplitMode mode);
// Every mode's name, in enum order, for option lists.
std::vector<std::string> split_mode_names();

// "auto", "sweep" or "span"; throws InvalidInputError `<what>: "<text>" is
// not one of auto, sweep, span` for anything else.
CutSurface parse_cut_surface(std::string_view text, const std::string& what = "surface");
std::string cut_surface_name(CutSurface surface);
std::vector<std::string> cut_surface_names();  // in enum order

// Throws InvalidInputError `<what>: ...` unless the thickness is a positive,
// finite length.
void check_thickness(double thickness, const std::string& what);
// Skin mode: throws InvalidInputError `<what>: ... does not fit ...` unless a
// skin that thick is thinner than the part's smallest extent (its bounding
// box's shortest side).
void check_skin_fits(double thickness, const Box3& part, const std::string& what);
// A direction a user gave: finite and not zero. Returns it normalised;
// throws InvalidInputError `<what>: ... is not a direction` otherwise.
Vec3 user_direction(const Vec3& direction, const std::string& what);

// All of it, as both splits check their options before any work: a known
// mode, the thickness (and, in skin mode, that it fits in `part`), a finite
// direction (zero allowed: the mean normal).
void check_split_options(const SplitOptions& options, const Box3& part, const std::string& what);

// Calls options.on_step(name) when there is one.
void report_step(const SplitOptions& options, const std::string& name);

}  // namespace shotpaint
