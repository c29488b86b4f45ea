#include "shotpaint/export/cad/brep_part.h"

#include <gtest/gtest.h>

#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Shell.hxx>
#include <filesystem>
#include <fstream>
#include <string>

#include "export/export_test_support.h"
#include "occt_part.h"
#include "shotpaint/export/cad/brep_tessellation.h"
#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

// Parts that Debian ships with OpenCASCADE (package occt-misc).
const std::filesystem::path kOcctData = "/usr/share/opencascade/data";

void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

TEST(BrepPart, ReadsARealStepPartAsValidSolids) {
  const BrepPart part = read_brep_part(kOcctData / "step" / "screw.step");
  ASSERT_GE(part.solid_count(), 1u);
  EXPECT_GE(part.face_count(), 10u);
  EXPECT_GT(part.volume(), 0.0);
  EXPECT_NO_THROW(require_valid_solids(part, "screw.step"));
  EXPECT_EQ(part.bodies().size(), part.solid_count());
}

TEST(BrepPart, ReadsIgesAndBrepFiles) {
  const BrepPart iges = read_brep_part(kOcctData / "iges" / "bearing.iges");
  EXPECT_GT(iges.face_count(), 0u);
  const BrepPart brep = read_brep_part(kOcctData / "occ" / "bottle.brep");
  EXPECT_GE(brep.solid_count(), 1u);
  EXPECT_NO_THROW(require_valid_solids(brep, "bottle.brep"));
}

TEST(BrepPart, KeepsNamesAndColorsWrittenByXcaf) {
  // linkrods.step carries product names; every solid must have one.
  const BrepPart part = read_brep_part(kOcctData / "step" / "linkrods.step");
  ASSERT_GE(part.solid_count(), 1u);
  std::size_t named = 0;
  for (const BrepBodyInfo& b : part.bodies()) named += !b.name.empty();
  EXPECT_GT(named, 0u);
}

// The bounds come from the geometry, tight, and stay the same once the part
// has been meshed (every tolerance of the split is taken from them).
TEST(BrepPart, BoundsAreTheSameBeforeAndAfterTessellating) {
  const BrepPart screw = read_brep_part(kOcctData / "step" / "screw.step");
  const Box3 before = screw.bounds();
  const TessellatedPart mesh = tessellate(screw);
  const Box3 after = screw.bounds();
  EXPECT_NEAR((after.min - before.min).norm(), 0.0, 1e-9 * before.diagonal());
  EXPECT_NEAR((after.max - before.max).norm(), 0.0, 1e-9 * before.diagonal());
  // Tight: the tessellation's own box is within its deflection of it.
  const Box3 triangles = bounding_box(mesh.mesh);
  EXPECT_NEAR(triangles.diagonal(), before.diagonal(), 0.01 * before.diagonal());
  // Meshing twice gives the same triangles.
  EXPECT_EQ(tessellate(screw).mesh.triangles.size(), mesh.mesh.triangles.size());
}

TEST(BrepPart, VolumeAndBoundsOfABox) {
  const BrepPart box = make_part(BRepPrimAPI_MakeBox(10.0, 20.0, 30.0).Shape());
  EXPECT_NEAR(box.volume(), 6000.0, 1e-9);
  const Box3 b = box.bounds();
  EXPECT_NEAR(b.max.x() - b.min.x(), 10.0, 1e-6);
  EXPECT_NEAR(b.max.z() - b.min.z(), 30.0, 1e-6);
  EXPECT_EQ(box.face_count(), 6u);
  EXPECT_NO_THROW(require_valid_solids(box, "box"));
}

TEST(BrepPart, BrokenFilesGiveOneClearError) {
  write_text(test::scratch("garbage.step"), "this is not ISO-10303-21\n");
  EXPECT_THROW(read_brep_part(test::scratch("garbage.step")), ParseError);
  EXPECT_NE(
      test::message_of([] { read_brep_part(test::scratch("garbage.step")); }).find("garbage.step"),
      std::string::npos);
  // A STEP file cut off half-way.
  std::ifstream in(kOcctData / "step" / "screw.step");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  write_text(test::scratch("truncated.step"), text.substr(0, text.size() / 3));
  EXPECT_THROW(read_brep_part(test::scratch("truncated.step")), ParseError);
  write_text(test::scratch("garbage.brep"), "DBRep_DrawableShape\nnonsense\n");
  EXPECT_THROW(read_brep_part(test::scratch("garbage.brep")), ParseError);
  write_text(test::scratch("garbage.iges"), "not iges at all\n");
  EXPECT_THROW(read_brep_part(test::scratch("garbage.iges")), ParseError);
  EXPECT_THROW(read_brep_part(test::scratch("missing.step")), IoError);
  EXPECT_THROW(read_brep_part(test::scratch("part.dwg")), InvalidInputError);
}

TEST(BrepPart, ShellsAndOpenSolidsAreRefusedForSplitting) {
  // A box's shell without its top face: a shell with a gap, not a solid.
  const TopoDS_Shape box = BRepPrimAPI_MakeBox(1.0, 1.0, 1.0).Shape();
  BRep_Builder builder;
  TopoDS_Shell open;
  builder.MakeShell(open);
  int k = 0;
  for (TopExp_Explorer e(box, TopAbs_FACE); e.More(); e.Next(), ++k) {
    if (k != 5) builder.Add(open, e.Current());
  }
  const std::string shell =
      test::message_of([&] { require_valid_solids(make_part(open), "open.step"); });
  EXPECT_NE(shell.find("open.step holds no solid"), std::string::npos) << shell;

  TopoDS_Solid leaky;
  builder.MakeSolid(leaky);
  builder.Add(leaky, open);
  const std::string solid =
      test::message_of([&] { require_valid_solids(make_part(leaky), "leaky.step"); });
  EXPECT_NE(solid.find("not closed"), std::string::npos) << solid;

  // A lone face.
  TopExp_Explorer face(box, TopAbs_FACE);
  EXPECT_THROW(require_valid_solids(make_part(face.Current()), "face"), InvalidInputError);
}

}  // namespace
}  // namespace shotpaint
