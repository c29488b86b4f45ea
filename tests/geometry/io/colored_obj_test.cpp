#include "shotpaint/geometry/io/colored_obj.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "geometry/expect_error.h"
#include "geometry/test_meshes.h"
#include "shotpaint/geometry/io/mesh_io.h"

namespace shotpaint {
namespace {

namespace fs = std::filesystem;

fs::path fresh(const std::string& name) {
  const fs::path folder = fs::temp_directory_path() / ("shotpaint_colored_obj_" + name);
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

// A cube whose top two triangles are material 3 and one side material 1.
LeafMesh painted_cube() {
  LeafMesh leaves;
  leaves.mesh = test::make_cube(Vec3(1.0, -2.0, 0.5), 0.1);
  leaves.materials.assign(leaves.mesh.triangles.size(), 0);
  leaves.materials[2] = leaves.materials[3] = 3;  // z = 1
  leaves.materials[4] = 1;
  return leaves;
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ColoredObj, GroupsFacesByMaterialWithTheirColors) {
  const fs::path folder = fresh("groups");
  MaterialTable materials;
  materials.set({3, "TPE soft touch", {255, 0, 51}});
  const LeafMesh leaves = painted_cube();
  write_colored_obj(folder / "cube.obj", leaves, materials);

  // The geometry reads back through the ordinary OBJ reader, exactly.
  const TriangleMesh back = read_mesh(folder / "cube.obj");
  ASSERT_EQ(back.positions.size(), leaves.mesh.positions.size());
  ASSERT_EQ(back.triangles.size(), leaves.mesh.triangles.size());
  for (std::size_t v = 0; v < back.positions.size(); ++v) {
    EXPECT_EQ(back.positions[v], leaves.mesh.positions[v]) << v;  // round-trip digits
  }

  // Faces per usemtl, and the library's colours.
  std::map<std::string, int> faces;
  std::string current, library;
  std::istringstream obj(read_all(folder / "cube.obj"));
  for (std::string line; std::getline(obj, line);) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "mtllib") words >> library;
    if (key == "usemtl") words >> current;
    if (key == "f") ++faces[current];
  }
  EXPECT_EQ(library, "cube.mtl");
  EXPECT_EQ(faces, (std::map<std::string, int>{{"m0_Base", 9},
                                               {obj_material_name(1, materials.at(1).name), 1},
                                               {"m3_TPE_soft_touch", 2}}));
  std::map<std::string, std::array<double, 3>> kd;
  std::istringstream mtl(read_all(folder / "cube.mtl"));
  for (std::string line; std::getline(mtl, line);) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "newmtl") words >> current;
    if (key == "Kd") words >> kd[current][0] >> kd[current][1] >> kd[current][2];
  }
  ASSERT_EQ(kd.size(), 3u);  // materials not in use are left out
  EXPECT_DOUBLE_EQ(kd["m3_TPE_soft_touch"][0], 1.0);
  EXPECT_DOUBLE_EQ(kd["m3_TPE_soft_touch"][1], 0.0);
  EXPECT_DOUBLE_EQ(kd["m3_TPE_soft_touch"][2], 0.2);
}

TEST(ColoredObj, BadMeshesAreRefusedAndNothingIsWritten) {
  const fs::path folder = fresh("bad");
  const MaterialTable materials;
  LeafMesh short_list = painted_cube();
  short_list.materials.pop_back();
  test::expect_invalid([&] { write_colored_obj(folder / "a.obj", short_list, materials); },
                       "11 materials for 12 triangles");
  LeafMesh beyond = painted_cube();
  beyond.materials[5] = kMaterialCount;
  test::expect_invalid([&] { write_colored_obj(folder / "b.obj", beyond, materials); },
                       "triangle 5 has material 16");
  LeafMesh dangling = painted_cube();
  dangling.mesh.triangles[7][1] = 8;
  test::expect_invalid([&] { write_colored_obj(folder / "c.obj", dangling, materials); },
                       "triangle 7 refers to vertex 8");
  EXPECT_TRUE(fs::is_empty(folder));
  EXPECT_THROW(write_colored_obj(folder / "missing" / "d.obj", painted_cube(), materials), IoError);
  EXPECT_TRUE(fs::is_empty(folder));
}

TEST(ColoredObj, MaterialNamesStayOneWord) {
  EXPECT_EQ(obj_material_name(2, "TPE grip"), "m2_TPE_grip");
  EXPECT_EQ(obj_material_name(15, "a\tb\nc"), "m15_a_b_c");
}

}  // namespace
}  // namespace shotpaint
