// A CAD part as exact B-rep geometry: read from STEP, IGES or BRep, or built
// in code. The part keeps the names and colours its file gave its bodies and
// faces. This header keeps OpenCASCADE out of its users: the shape lives
// behind an opaque pointer, reached only by the B-rep translation units.
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "shotpaint/geometry/materials.h"
#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint {

struct Rgb {
  double r = 0.0, g = 0.0, b = 0.0;  // each in [0, 1]
};

struct BrepBodyInfo {
  std::string name;          // as the file named it; may be empty
  std::optional<Rgb> color;  // the body's colour, if the file gave one
  // The molding material a split assigned to the body (STEP writes its name
  // as the body's material); absent for parts read from files.
  std::optional<MaterialInfo> material;
};

class BrepPart {
 public:
  struct Impl;  // the OCCT shape and its attributes; see occt_part.h

  BrepPart();
  explicit BrepPart(std::unique_ptr<Impl> impl);
  BrepPart(BrepPart&&) noexcept;
  BrepPart& operator=(BrepPart&&) noexcept;
  BrepPart(const BrepPart&) = delete;
  BrepPart& operator=(const BrepPart&) = delete;
  ~BrepPart();

  std::size_t solid_count() const;
  std::size_t face_count() const;  // faces of the whole part, in their fixed order
  // Solids, in file order, with their names and colours.
  const std::vector<BrepBodyInfo>& bodies() const;
  // The colour a face was given, if any (else its body's).
  std::optional<Rgb> face_color(std::size_t face) const;
  double volume() const;  // of all solids, in cubic model units
  Box3 bounds() const;

  const Impl& impl() const { return *impl_; }
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

// Reads a part by its extension: .step/.stp, .iges/.igs, .brep/.brp.
// Throws IoError when the file cannot be opened, ParseError (file, what) when
// the translator cannot read it or finds no shape, InvalidInputError for an
// unknown extension.
BrepPart read_brep_part(const std::filesystem::path& file);

// Throws InvalidInputError, naming `what` and the offending shapes, unless
// the part holds at least one solid and every solid is closed and valid
// (BRepCheck_Analyzer): a shell with gaps or a lone face is refused here.
void require_valid_solids(const BrepPart& part, const std::string& what);

}  // namespace shotpaint
