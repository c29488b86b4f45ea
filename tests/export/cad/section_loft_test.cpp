#include "shotpaint/export/cad/section_loft.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

TEST(SectionLoft, TwoEqualCirclesMakeACylinder) {
  const BrepPart part = loft_elliptical_sections({{0, 5, 5, 0}, {40, 5, 5, 0}}, "cylinder");
  EXPECT_EQ(part.solid_count(), 1u);
  EXPECT_NO_THROW(require_valid_solids(part, "cylinder"));
  EXPECT_EQ(part.face_count(), 3u);  // the side and two flat ends
  EXPECT_NEAR(part.volume(), std::numbers::pi * 25.0 * 40.0, 1e-6 * part.volume());
  const Box3 b = part.bounds();
  EXPECT_NEAR(b.min.x(), 0.0, 1e-6);
  EXPECT_NEAR(b.max.x(), 40.0, 1e-6);
  EXPECT_NEAR(b.max.y(), 5.0, 1e-3);
  EXPECT_NEAR(b.max.z(), 5.0, 1e-3);
}

TEST(SectionLoft, HalfAxesLieAlongYAndZEitherWayRound) {
  // Wide sections (y the major axis) and tall ones (z the major axis), lifted.
  for (const bool tall : {false, true}) {
    const double w = tall ? 2.0 : 6.0, h = tall ? 6.0 : 2.0;
    const BrepPart part = loft_elliptical_sections({{0, w, h, 1.0}, {30, w, h, 1.0}}, "bar");
    const Box3 b = part.bounds();
    EXPECT_NEAR(b.max.y() - b.min.y(), 2.0 * w, 1e-2) << tall;
    EXPECT_NEAR(b.max.z() - b.min.z(), 2.0 * h, 1e-2) << tall;
    EXPECT_NEAR(0.5 * (b.max.z() + b.min.z()), 1.0, 1e-2) << tall;
    EXPECT_NEAR(part.volume(), std::numbers::pi * w * h * 30.0, 1e-6 * part.volume()) << tall;
  }
}

TEST(SectionLoft, ATaperLiesBetweenItsEndSections) {
  const BrepPart part =
      loft_elliptical_sections({{0, 8, 6, 0}, {50, 9, 7, 1}, {100, 4, 3, -1}}, "grip");
  EXPECT_NO_THROW(require_valid_solids(part, "grip"));
  const double smallest = std::numbers::pi * 4 * 3 * 100, largest = std::numbers::pi * 9 * 7 * 100;
  EXPECT_GT(part.volume(), smallest);
  EXPECT_LT(part.volume(), largest);
}

TEST(SectionLoft, BadSectionsAreRefusedByName) {
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  const std::vector<std::vector<EllipticalSection>> bad = {
      {},
      {{0, 1, 1, 0}},
      {{0, 1, 1, 0}, {0, 1, 1, 0}},  // x does not increase
      {{5, 1, 1, 0}, {1, 1, 1, 0}},
      {{0, 0, 1, 0}, {1, 1, 1, 0}},  // a zero half-axis
      {{0, 1, -1, 0}, {1, 1, 1, 0}},
      {{0, 1, nan, 0}, {1, 1, 1, 0}},
      {{0, 1, 1, 0}, {inf, 1, 1, 0}},
      {{0, 1, 1, nan}, {1, 1, 1, 0}},
  };
  for (std::size_t i = 0; i < bad.size(); ++i) {
    try {
      loft_elliptical_sections(bad[i], "handle");
      ADD_FAILURE() << "case " << i << " was lofted";
    } catch (const InvalidInputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("handle: ", 0), 0u) << e.what();
    }
  }
}

}  // namespace
}  // namespace shotpaint
