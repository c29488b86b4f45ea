#include "shotpaint/export/cad/brep_text.h"

#include <gtest/gtest.h>

#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRep_Builder.hxx>
#include <TopoDS_Compound.hxx>

#include "occt_part.h"
#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

const std::filesystem::path kOcctData = "/usr/share/opencascade/data";

TEST(BrepText, ARealPartCrossesAsTextUnchanged) {
  const BrepPart part = read_brep_part(kOcctData / "step" / "screw.step");
  const std::string text = brep_text_of(part);
  ASSERT_GT(text.size(), 1000u);
  const BrepPart back = part_from_brep_text(text);
  EXPECT_EQ(back.face_count(), part.face_count());
  EXPECT_EQ(back.solid_count(), part.solid_count());
  EXPECT_NEAR(back.volume(), part.volume(), 1e-9 * part.volume());
  EXPECT_NO_THROW(require_valid_solids(back, "screw from text"));
}

TEST(BrepText, EachSolidCrossesOnItsOwn) {
  BRep_Builder b;
  TopoDS_Compound two;
  b.MakeCompound(two);
  b.Add(two, BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), 1, 2, 3).Solid());
  b.Add(two, BRepPrimAPI_MakeBox(gp_Pnt(5, 0, 0), 2, 2, 2).Solid());
  const BrepPart part = make_part(two);
  ASSERT_EQ(part.solid_count(), 2u);
  EXPECT_NEAR(part_from_brep_text(brep_text_of_solid(part, 0)).volume(), 6.0, 1e-9);
  EXPECT_NEAR(part_from_brep_text(brep_text_of_solid(part, 1)).volume(), 8.0, 1e-9);
  EXPECT_THROW(brep_text_of_solid(part, 2), InvalidInputError);
}

TEST(BrepText, TextThatIsNotAShapeIsAParseError) {
  for (const std::string& bad :
       {std::string(), std::string("hello"),
        std::string("DBRep_DrawableShape\n\nCASCADE Topology V1\nLocations 3\n")}) {
    EXPECT_THROW(part_from_brep_text(bad), ParseError) << bad;
  }
  // A real shape cut short.
  const BrepPart part = make_part(BRepPrimAPI_MakeBox(1, 1, 1).Solid());
  const std::string text = brep_text_of(part);
  EXPECT_THROW(part_from_brep_text(text.substr(0, text.size() / 2)), ParseError);
}

}  // namespace
}  // namespace shotpaint
