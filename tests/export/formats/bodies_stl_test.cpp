#include "shotpaint/export/formats/bodies_stl.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "export/export_test_support.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/mesh_io.h"

namespace shotpaint {
namespace {

namespace fs = std::filesystem;

std::vector<MeshBody> two_bodies() {
  return {
      MeshBody{"substrate", MaterialInfo{0, "PP", {128, 128, 128}},
               test::make_box(Vec3(-1.5, 2.25, 10.0), Vec3(3.0, 1.0 / 3.0, 0.7))},
      MeshBody{"TPE grip skin", MaterialInfo{1, "TPE", {32, 96, 192}}, test::make_tetrahedron()}};
}

// The triangles as corner positions rounded to float, as binary STL stores
// them; the reader welds vertices, so compare corners, not indices.
std::vector<std::array<Vec3, 3>> float_corners(const TriangleMesh& mesh) {
  std::vector<std::array<Vec3, 3>> out;
  for (const Tri& t : mesh.triangles) {
    std::array<Vec3, 3> corners;
    for (int k = 0; k < 3; ++k) corners[k] = mesh.positions[t[k]].cast<float>().cast<double>();
    out.push_back(corners);
  }
  return out;
}

TEST(BodiesStl, WritesOneFilePerBodyThatReadsBack) {
  const fs::path folder =
      test::fresh_folder("bodies_stl_round_trip") / "new" / "stl";  // created by the call
  const std::vector<MeshBody> bodies = two_bodies();
  const std::vector<fs::path> paths = write_bodies_stl(folder, bodies);
  ASSERT_EQ(paths.size(), 2u);
  EXPECT_EQ(paths[0], folder / "0_substrate.stl");
  EXPECT_EQ(paths[1], folder / "1_TPE_grip_skin.stl");
  EXPECT_EQ(test::entry_count(folder), 2u);
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    SCOPED_TRACE(bodies[i].name);
    ASSERT_TRUE(fs::is_regular_file(paths[i]));
    // Binary STL: 80-byte header, count, 50 bytes per triangle.
    EXPECT_EQ(fs::file_size(paths[i]), 84 + 50 * bodies[i].mesh.triangles.size());
    const TriangleMesh back = read_stl(paths[i]);
    EXPECT_EQ(back.positions.size(), bodies[i].mesh.positions.size());
    ASSERT_EQ(back.triangles.size(), bodies[i].mesh.triangles.size());
    const auto expected = float_corners(bodies[i].mesh);
    const auto got = float_corners(back);
    for (std::size_t t = 0; t < expected.size(); ++t) {
      for (int k = 0; k < 3; ++k) EXPECT_EQ(got[t][k], expected[t][k]) << "triangle " << t;
    }
  }
}

TEST(BodiesStl, NamesAreReducedToSafeFileNames) {
  const fs::path outer = test::fresh_folder("bodies_stl_names");
  const fs::path folder = outer / "stl";
  std::vector<MeshBody> bodies(5, two_bodies()[1]);
  bodies[0].name = "TPE grip skin/../x";
  bodies[1].name = "../../etc/passwd";
  bodies[2].name = "";
  bodies[3].name = "Grün*?<>|\\:weich";
  bodies[4].name = std::string(300, 'a');
  const std::vector<fs::path> paths = write_bodies_stl(folder, bodies);
  ASSERT_EQ(paths.size(), 5u);
  EXPECT_EQ(paths[0].filename(), "0_TPE_grip_skin_x.stl");
  EXPECT_EQ(paths[1].filename(), "1_etc_passwd.stl");
  EXPECT_EQ(paths[2].filename(), "2_body.stl");
  EXPECT_EQ(paths[3].filename(), "3_Gr_n_weich.stl");
  EXPECT_EQ(paths[4].filename(), "4_" + std::string(64, 'a') + ".stl");
  for (const fs::path& p : paths) {
    EXPECT_EQ(p.parent_path(), folder);
    EXPECT_TRUE(fs::is_regular_file(p)) << p;
  }
  EXPECT_EQ(test::entry_count(folder), 5u);
  EXPECT_EQ(test::entry_count(outer), 1u) << "nothing may land beside the folder";
}

TEST(BodiesStl, RefusesEmptyInput) {
  const fs::path folder = test::fresh_folder("bodies_stl_empty");
  EXPECT_THROW(write_bodies_stl(folder / "out", {}), InvalidInputError);
  std::vector<MeshBody> bodies = two_bodies();
  bodies[1].mesh.triangles.clear();
  try {
    write_bodies_stl(folder / "out", bodies);
    ADD_FAILURE() << "expected InvalidInputError";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("body 1 \"TPE grip skin\" has no triangles"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(test::entry_count(folder), 0u) << "not even the folder may be created";
}

TEST(BodiesStl, UnwritableFolderIsAnIoErrorAndLeavesNothing) {
  const fs::path folder = test::fresh_folder("bodies_stl_unwritable");
  const fs::path file = folder / "plain_file";
  std::ofstream(file) << "not a folder";
  EXPECT_THROW(write_bodies_stl(file / "stl", two_bodies()), IoError);
  EXPECT_THROW(write_bodies_stl(file, two_bodies()), IoError);
  EXPECT_EQ(test::entry_count(folder), 1u);
  EXPECT_EQ(fs::file_size(file), 12u);
}

TEST(BodiesStl, FailureHalfwayRemovesTheFilesAlreadyWritten) {
  const fs::path folder = test::fresh_folder("bodies_stl_halfway");
  // A non-empty folder where the second file should go: its rename fails.
  fs::create_directories(folder / "out" / "1_TPE_grip_skin.stl" / "inner");
  EXPECT_THROW(write_bodies_stl(folder / "out", two_bodies()), IoError);
  EXPECT_FALSE(fs::exists(folder / "out" / "0_substrate.stl"));
  EXPECT_EQ(test::entry_count(folder / "out"), 1u);  // only the obstacle, no temporary

  // The same when the folders were made by the call: they go too.
  const fs::path deep = folder / "a" / "b";
  std::vector<MeshBody> bodies = two_bodies();
  bodies[1].mesh.triangles[2][1] = 99;  // write_stl refuses it after the first file
  EXPECT_THROW(write_bodies_stl(deep, bodies), InvalidInputError);
  EXPECT_FALSE(fs::exists(folder / "a"));
}

}  // namespace
}  // namespace shotpaint
