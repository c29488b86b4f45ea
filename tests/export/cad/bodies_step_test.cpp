#include "shotpaint/export/cad/bodies_step.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <BRepGProp.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <GProp_GProps.hxx>
#include <IGESControl_Controller.hxx>
#include <Interface_Static.hxx>
#include <STEPCAFControl_Controller.hxx>
#include <TopExp_Explorer.hxx>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gp_Ax2.hxx>
#include <gp_Pnt.hxx>
#include <iostream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "export/export_test_support.h"
#include "occt_part.h"
#include "shotpaint/export/cad/body_meshes.h"
#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

namespace fs = std::filesystem;

double volume_of(const TopoDS_Shape& solid) {
  GProp_GProps props;
  BRepGProp::VolumeProperties(solid, props);
  return props.Mass();
}

// What the test wrote for one body: the values a reader must find again.
struct Expected {
  std::string name;
  Rgb color;
  double volume;
};

// A substrate box, a grip cylinder well apart from it, and a small marker box
// whose own colour overrides its material's.
struct Bodies {
  BrepPart part;
  std::vector<Expected> expected;
};

Bodies three_bodies() {
  const MaterialInfo pp{0, "PP", {200, 200, 190}};
  const MaterialInfo tpe{1, "TPE", {32, 96, 192}};
  const MaterialInfo tpu{2, "TPU", {10, 200, 40}};
  std::vector<TopoDS_Shape> solids = {
      BRepPrimAPI_MakeBox(40.0, 10.0, 8.0).Shape(),
      BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(60.0, 0.0, 0.0), gp::DZ()), 4.0, 30.0).Shape(),
      BRepPrimAPI_MakeBox(gp_Pnt(0.0, 30.0, 0.0), 5.0, 5.0, 5.0).Shape(),
  };
  std::vector<BrepBodyInfo> infos(3);
  infos[0].name = "substrate";
  infos[0].material = pp;
  infos[1].name = "TPE grip skin";
  infos[1].material = tpe;
  infos[2].name = "marker";
  infos[2].material = tpu;
  infos[2].color = Rgb{0.9, 0.1, 0.3};
  Bodies out{make_bodies(solids, infos), {}};
  out.expected = {
      {"substrate", {200 / 255.0, 200 / 255.0, 190 / 255.0}, 40.0 * 10.0 * 8.0},
      {"TPE grip skin", {32 / 255.0, 96 / 255.0, 192 / 255.0}, std::numbers::pi * 16.0 * 30.0},
      {"marker", {0.9, 0.1, 0.3}, 125.0},
  };
  return out;
}

// Colours are display (sRGB) values on both sides: what a material's "#rrggbb"
// means, what the files carry and what FreeCAD shows.
void expect_color(const std::optional<Rgb>& got, const Rgb& want, const std::string& body) {
  ASSERT_TRUE(got.has_value()) << body << " lost its colour";
  EXPECT_NEAR(got->r, want.r, 0.5 / 255.0) << body;
  EXPECT_NEAR(got->g, want.g, 0.5 / 255.0) << body;
  EXPECT_NEAR(got->b, want.b, 0.5 / 255.0) << body;
}

class BodiesCad : public ::testing::TestWithParam<BodiesCadFormat> {
 protected:
  BodiesCadOptions options() const {
    BodiesCadOptions o;
    o.format = GetParam();
    return o;
  }
  std::string extension() const { return GetParam() == BodiesCadFormat::kStep ? ".step" : ".igs"; }
};

TEST_P(BodiesCad, ReadBackKeepsEverySolidWithItsNameColorAndVolume) {
  const fs::path folder = test::fresh_folder("bodies_step_roundtrip" + extension());
  const fs::path path = folder / ("bodies" + extension());
  const Bodies bodies = three_bodies();
  write_bodies_cad(path, bodies.part, options());
  EXPECT_EQ(test::entry_count(folder), 1u);

  const BrepPart back = read_brep_part(path);
  ASSERT_EQ(back.solid_count(), bodies.expected.size());
  for (std::size_t i = 0; i < bodies.expected.size(); ++i) {
    const Expected& want = bodies.expected[i];
    EXPECT_EQ(back.bodies()[i].name, want.name);
    expect_color(back.bodies()[i].color, want.color, want.name);
    const double volume = volume_of(back.impl().solids(static_cast<int>(i) + 1));
    EXPECT_NEAR(volume, want.volume, 1e-6 * want.volume) << want.name;
  }
}

TEST_P(BodiesCad, WritesNothingToStdout) {
  const fs::path path = test::fresh_folder("bodies_step_quiet" + extension()) / ("q" + extension());
  const Bodies bodies = three_bodies();
  ::testing::internal::CaptureStdout();
  write_bodies_cad(path, bodies.part, options());
  std::cout << std::flush;
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "");
  EXPECT_TRUE(fs::exists(path));
}

TEST_P(BodiesCad, PartWithoutSolidIsInvalidInputAndWritesNothing) {
  const fs::path folder = test::fresh_folder("bodies_step_nosolid" + extension());
  const TopExp_Explorer face(BRepPrimAPI_MakeBox(1.0, 1.0, 1.0).Shape(), TopAbs_FACE);
  EXPECT_THROW(write_bodies_cad(folder / ("f" + extension()), make_part(face.Current()), options()),
               InvalidInputError);
  EXPECT_THROW(write_bodies_cad(folder / ("e" + extension()), BrepPart(), options()),
               InvalidInputError);
  EXPECT_EQ(test::entry_count(folder), 0u);
}

TEST_P(BodiesCad, UnwritableTargetsAreIoErrorsAndLeaveNothing) {
  const fs::path folder = test::fresh_folder("bodies_step_unwritable" + extension());
  const Bodies bodies = three_bodies();
  EXPECT_THROW(write_bodies_cad(folder / "missing" / ("b" + extension()), bodies.part, options()),
               IoError);
  EXPECT_FALSE(fs::exists(folder / "missing"));

  const fs::path taken = folder / ("taken" + extension());
  fs::create_directories(taken / "inner");
  EXPECT_THROW(write_bodies_cad(taken, bodies.part, options()), IoError);
  EXPECT_TRUE(fs::is_directory(taken / "inner"));
  EXPECT_EQ(test::entry_count(folder), 1u);  // only the folder in the way
}

TEST_P(BodiesCad, BadColorIsInvalidInputNamingTheBody) {
  const fs::path folder = test::fresh_folder("bodies_step_badcolour" + extension());
  std::vector<BrepBodyInfo> infos(2);
  infos[1].name = "grip";
  infos[1].color = Rgb{0.5, 1.5, 0.0};
  const BrepPart part = make_bodies({BRepPrimAPI_MakeBox(1.0, 1.0, 1.0).Shape(),
                                     BRepPrimAPI_MakeBox(gp_Pnt(3, 0, 0), 1.0, 1.0, 1.0).Shape()},
                                    infos);
  try {
    write_bodies_cad(folder / ("c" + extension()), part, options());
    ADD_FAILURE() << "no exception";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("body 2 (grip)"), std::string::npos) << e.what();
  }
  EXPECT_EQ(test::entry_count(folder), 0u);
}

// The translators' settings are process-wide: ours must not leak into the
// caller's next export, nor the caller's into our files.
TEST_P(BodiesCad, UsesItsOwnTranslatorSettingsAndRestoresTheCallers) {
  // A caller that has used the translators: their settings exist only once
  // the controllers are initialised (in a fresh process, as ctest runs each
  // test, they do not yet).
  STEPCAFControl_Controller::Init();
  IGESControl_Controller::Init();
  const std::string schema = Interface_Static::CVal("write.step.schema");
  const int iges_mode = Interface_Static::IVal("write.iges.brep.mode");
  ASSERT_TRUE(Interface_Static::SetCVal("write.step.schema", "AP203"));
  ASSERT_TRUE(Interface_Static::SetIVal("write.iges.brep.mode", 0));
  const fs::path path =
      test::fresh_folder("bodies_step_settings" + extension()) / ("s" + extension());
  write_bodies_cad(path, three_bodies().part, options());
  EXPECT_STREQ(Interface_Static::CVal("write.step.schema"), "AP203");
  EXPECT_EQ(Interface_Static::IVal("write.iges.brep.mode"), 0);
  Interface_Static::SetCVal("write.step.schema", schema.c_str());
  Interface_Static::SetIVal("write.iges.brep.mode", iges_mode);
  if (GetParam() == BodiesCadFormat::kStep) {
    EXPECT_NE(test::read_text(path).find("AUTOMOTIVE_DESIGN"), std::string::npos);
  }
  EXPECT_EQ(read_brep_part(path).solid_count(), 3u);  // solids, not loose faces
}

INSTANTIATE_TEST_SUITE_P(Formats, BodiesCad,
                         ::testing::Values(BodiesCadFormat::kStep, BodiesCadFormat::kIges),
                         [](const ::testing::TestParamInfo<BodiesCadFormat>& format) {
                           return format.param == BodiesCadFormat::kStep ? "Step" : "Iges";
                         });

// STEP entities of a file by id, each on one line ("PRODUCT('a','a','',(#8))").
std::map<int, std::string> step_entities(const std::string& text) {
  std::string flat;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n' || text[i] == '\r') {
      while (i + 1 < text.size() && text[i + 1] == ' ') ++i;  // continuation indent
      continue;
    }
    flat += text[i];
  }
  std::map<int, std::string> out;
  static const std::regex entity(R"(#(\d+)\s*=\s*([^;]*);)");
  for (std::sregex_iterator it(flat.begin(), flat.end(), entity), end; it != end; ++it) {
    out[std::stoi((*it)[1])] = (*it)[2];
  }
  return out;
}

std::vector<int> references(const std::string& entity) {
  std::vector<int> out;
  static const std::regex ref(R"(#(\d+))");
  for (std::sregex_iterator it(entity.begin(), entity.end(), ref), end; it != end; ++it) {
    out.push_back(std::stoi((*it)[1]));
  }
  return out;
}

std::string quoted(const std::string& entity, std::size_t index) {
  static const std::regex text(R"('([^']*)')");
  std::size_t k = 0;
  for (std::sregex_iterator it(entity.begin(), entity.end(), text), end; it != end; ++it, ++k) {
    if (k == index) return (*it)[1];
  }
  return "(none)";
}

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.rfind(prefix, 0) == 0;
}

// Product name -> material name, following the chain STEPCAFControl_Writer
// builds: PRODUCT <- PRODUCT_DEFINITION_FORMATION <- PRODUCT_DEFINITION <-
// PROPERTY_DEFINITION('material property','material name') <-
// PROPERTY_DEFINITION_REPRESENTATION -> REPRESENTATION('material name') ->
// DESCRIPTIVE_REPRESENTATION_ITEM(material name, description).
std::map<std::string, std::string> step_materials(const std::map<int, std::string>& e) {
  std::map<std::string, std::string> out;
  for (const auto& [id, pdr] : e) {
    if (!starts_with(pdr, "PROPERTY_DEFINITION_REPRESENTATION(")) continue;
    const auto refs = references(pdr);
    if (refs.size() != 2 || !e.count(refs[0]) || !e.count(refs[1])) continue;
    const std::string& property = e.at(refs[0]);
    const std::string& representation = e.at(refs[1]);
    if (!starts_with(property, "PROPERTY_DEFINITION('material property','material name'")) continue;
    if (!starts_with(representation, "REPRESENTATION('material name'")) continue;
    const std::string& item = e.at(references(representation).at(0));
    if (!starts_with(item, "DESCRIPTIVE_REPRESENTATION_ITEM(")) continue;
    const std::string& definition = e.at(references(property).at(0));
    if (!starts_with(definition, "PRODUCT_DEFINITION(")) continue;
    const std::string& formation = e.at(references(definition).at(0));
    const std::string& product = e.at(references(formation).at(0));
    if (!starts_with(product, "PRODUCT(")) continue;
    out[quoted(product, 0)] = quoted(item, 0);
  }
  return out;
}

std::vector<Rgb> step_colors(const std::map<int, std::string>& e) {
  std::vector<Rgb> out;
  static const std::regex rgb(R"(COLOUR_RGB\('[^']*',([^,]+),([^,]+),([^)]+)\))");
  for (const auto& [id, text] : e) {
    std::smatch m;
    if (std::regex_match(text, m, rgb))
      out.push_back({std::stod(m[1]), std::stod(m[2]), std::stod(m[3])});
  }
  return out;
}

// IGES colour definitions (entity 314): red, green, blue in percent.
std::vector<Rgb> iges_colors(const std::string& text) {
  std::vector<Rgb> out;
  static const std::regex rgb(R"(^314,([^,]+),([^,]+),([^,;]+))");
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    std::smatch m;
    if (line.size() >= 73 && line[72] == 'P' && std::regex_search(line, m, rgb)) {
      out.push_back({std::stod(m[1]) / 100.0, std::stod(m[2]) / 100.0, std::stod(m[3]) / 100.0});
    }
  }
  return out;
}

// The file carries the display colours themselves (sRGB, as FreeCAD reads
// them), not OCCT's linear values.
void expect_same_colors(std::vector<Rgb> got, const std::vector<Expected>& bodies) {
  ASSERT_EQ(got.size(), bodies.size());
  for (const Expected& want : bodies) {
    const auto near = [&](const Rgb& c) {
      return std::abs(c.r - want.color.r) < 1e-6 && std::abs(c.g - want.color.g) < 1e-6 &&
             std::abs(c.b - want.color.b) < 1e-6;
    };
    EXPECT_EQ(std::count_if(got.begin(), got.end(), near), 1) << want.name;
  }
}

TEST(BodiesCadStep, IsAp214WithEachMaterialNameOnItsOwnProduct) {
  const fs::path path = test::fresh_folder("bodies_step_materials") / "bodies.step";
  const Bodies bodies = three_bodies();
  write_bodies_cad(path, bodies.part);
  const std::string text = test::read_text(path);
  EXPECT_NE(text.find("FILE_SCHEMA(('AUTOMOTIVE_DESIGN"), std::string::npos);
  const auto entities = step_entities(text);
  const std::map<std::string, std::string> want = {
      {"substrate", "PP"}, {"TPE grip skin", "TPE"}, {"marker", "TPU"}};
  EXPECT_EQ(step_materials(entities), want);
  // No density is known, so none is written (no empty density representation).
  EXPECT_EQ(text.find("'density'"), std::string::npos);
  expect_same_colors(step_colors(entities), bodies.expected);
}

TEST(BodiesCadStep, UnnamedBodiesGetNumberedNamesAndBodiesWithoutMaterialNone) {
  const fs::path path = test::fresh_folder("bodies_step_unnamed") / "bodies.step";
  std::vector<BrepBodyInfo> infos(2);
  infos[1].name = "grip";
  infos[1].material = MaterialInfo{3, "TPE", {1, 2, 3}};
  write_bodies_cad(path, make_bodies({BRepPrimAPI_MakeBox(1.0, 1.0, 1.0).Shape(),
                                      BRepPrimAPI_MakeBox(gp_Pnt(3, 0, 0), 1.0, 1.0, 1.0).Shape()},
                                     infos));
  const BrepPart back = read_brep_part(path);
  ASSERT_EQ(back.solid_count(), 2u);
  EXPECT_EQ(back.bodies()[0].name, "body 1");
  EXPECT_FALSE(back.bodies()[0].color.has_value());
  EXPECT_EQ(back.bodies()[1].name, "grip");
  const std::map<std::string, std::string> want = {{"grip", "TPE"}};
  EXPECT_EQ(step_materials(step_entities(test::read_text(path))), want);
}

TEST(BodiesCadIges, ColorDefinitionsCarryTheDisplayColors) {
  const fs::path path = test::fresh_folder("bodies_step_iges_colours") / "bodies.igs";
  const Bodies bodies = three_bodies();
  write_bodies_cad(path, bodies.part, BodiesCadOptions{BodiesCadFormat::kIges});
  expect_same_colors(iges_colors(test::read_text(path)), bodies.expected);
}

TEST(BodyMeshes, TwoTouchingBoxesGiveTwoClosedMeshesWithTheirExactVolumes) {
  // The boxes share the plane x = 4, as a split's bodies share their cut.
  std::vector<BrepBodyInfo> infos(2);
  infos[0].name = "substrate";
  infos[1].name = "TPE grip skin";
  infos[1].material = MaterialInfo{2, "TPE", {32, 96, 192}};
  const BrepPart part =
      make_bodies({BRepPrimAPI_MakeBox(4.0, 3.0, 2.0).Shape(),
                   BRepPrimAPI_MakeBox(gp_Pnt(4.0, 0.0, 0.0), 1.5, 3.0, 2.0).Shape()},
                  infos);
  const std::vector<MeshBody> meshes = body_meshes(part);
  ASSERT_EQ(meshes.size(), 2u);
  const double volumes[] = {24.0, 9.0};
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(meshes[i].name, infos[i].name);
    EXPECT_GE(meshes[i].mesh.triangles.size(), 12u);
    EXPECT_EQ(test::unpaired_edges(meshes[i].mesh), 0u) << meshes[i].name;
    EXPECT_NEAR(test::signed_volume(meshes[i].mesh), volumes[i], 1e-9 * volumes[i])
        << meshes[i].name;
  }
  EXPECT_EQ(meshes[0].material.id, 0);
  EXPECT_EQ(meshes[0].material.name, MaterialTable().at(0).name);
  EXPECT_EQ(meshes[0].material.rgb, MaterialTable().at(0).rgb);
  EXPECT_EQ(meshes[1].material.id, 2);
  EXPECT_EQ(meshes[1].material.name, "TPE");
  EXPECT_EQ(meshes[1].material.rgb, (std::array<std::uint8_t, 3>{32, 96, 192}));
}

TEST(BodyMeshes, CurvedBodiesFollowTheDeflection) {
  std::vector<BrepBodyInfo> infos(1);
  const BrepPart part = make_bodies({BRepPrimAPI_MakeCylinder(5.0, 10.0).Shape()}, infos);
  TessellationOptions coarse, fine;
  coarse.linear_deflection = 0.1;
  fine.linear_deflection = 0.001;
  const auto a = body_meshes(part, coarse), b = body_meshes(part, fine);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_GT(b[0].mesh.triangles.size(), 4 * a[0].mesh.triangles.size());
  const double exact = std::numbers::pi * 25.0 * 10.0;
  EXPECT_LT(std::abs(test::signed_volume(b[0].mesh) - exact),
            std::abs(test::signed_volume(a[0].mesh) - exact));
  EXPECT_NEAR(test::signed_volume(b[0].mesh), exact, exact * 2.0 * fine.linear_deflection / 5.0);
}

// The real FreeCAD 0.20.2 (Debian's freecad package) importing what we wrote,
// through tests/freecad/check_step_bodies.py, which reports back in JSON.
const fs::path kFreecadScript = SHOTPAINT_FREECAD_CHECK;

bool executable(const char* path) { return ::access(path, X_OK) == 0; }

enum class FreecadRun { kHeadless, kGui };

// Runs FreeCAD on `step` with its own HOME (fresh preferences) and returns the
// script's report, or null after recording a failure with FreeCAD's output.
nlohmann::json import_in_freecad(const fs::path& folder, const fs::path& step, FreecadRun run,
                                 std::optional<bool> merge = std::nullopt) {
  const fs::path home = folder / "home", result = folder / "result.json",
                 log = folder / "freecad.log";
  fs::create_directories(home);
  std::string command = "HOME='" + home.string() + "' SHOTPAINT_STEP='" + step.string() +
                        "' SHOTPAINT_RESULT='" + result.string() +
                        "' QTWEBENGINE_DISABLE_SANDBOX=1 ";
  if (merge) command += std::string("SHOTPAINT_MERGE=") + (*merge ? "1 " : "0 ");
  command += run == FreecadRun::kGui
                 ? "timeout 300 xvfb-run -a -s '-screen 0 1280x1024x24' /usr/bin/freecad "
                 : "timeout 300 /usr/bin/freecadcmd ";
  command += "'" + kFreecadScript.string() + "' </dev/null >'" + log.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  if (!fs::exists(result)) {
    ADD_FAILURE() << "FreeCAD wrote no report (status " << status << "); its output:\n"
                  << test::read_text(log);
    return nullptr;
  }
  nlohmann::json report = nlohmann::json::parse(test::read_text(result));
  if (report.contains("error")) {
    ADD_FAILURE() << "the FreeCAD script failed:\n" << report["error"].get<std::string>();
    return nullptr;
  }
  return report;
}

// Exactly one imported object per body, found by label: a valid, closed solid
// of the body's volume. Returns the objects in the bodies' order.
std::vector<nlohmann::json> expect_bodies_arrived(const nlohmann::json& report,
                                                  const std::vector<Expected>& bodies) {
  std::vector<nlohmann::json> found;
  EXPECT_EQ(report["objects"].size(), bodies.size()) << report.dump(1);
  for (const Expected& want : bodies) {
    std::vector<nlohmann::json> named;
    for (const auto& object : report["objects"]) {
      if (object["Label"] == want.name) named.push_back(object);
    }
    EXPECT_EQ(named.size(), 1u) << want.name << " in " << report.dump(1);
    if (named.empty()) continue;
    const nlohmann::json& object = named.front();
    EXPECT_EQ(object["ShapeType"], "Solid") << want.name;
    EXPECT_TRUE(object["isValid"].get<bool>()) << want.name;
    EXPECT_TRUE(object["isClosed"].get<bool>()) << want.name;
    EXPECT_NEAR(object["Volume"].get<double>(), want.volume, 1e-6 * want.volume) << want.name;
    found.push_back(object);
  }
  return found;
}

class BodiesCadFreeCad : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!executable("/usr/bin/freecadcmd")) GTEST_SKIP() << "FreeCAD (freecadcmd) is not installed";
    // Part of the sources: missing, it is a broken checkout, not a machine without FreeCAD.
    ASSERT_TRUE(fs::exists(kFreecadScript)) << kFreecadScript;
  }
  void require_gui() {
    if (!executable("/usr/bin/freecad") ||
        std::system("command -v xvfb-run >/dev/null 2>&1") != 0) {
      GTEST_SKIP() << "FreeCAD's GUI or xvfb-run is not installed";
    }
  }
};

TEST_F(BodiesCadFreeCad, HeadlessImportGivesEveryBodyAsAValidNamedSolidOfItsVolume) {
  const fs::path folder = test::fresh_folder("bodies_step_freecad_headless");
  const Bodies bodies = three_bodies();
  write_bodies_cad(folder / "bodies.step", bodies.part);
  const nlohmann::json report =
      import_in_freecad(folder, folder / "bodies.step", FreecadRun::kHeadless);
  if (report.is_null()) return;
  EXPECT_FALSE(report["gui"].get<bool>());
  expect_bodies_arrived(report, bodies.expected);
}

// With "Enable STEP Compound merge" off, each body is an object of its own,
// shown in its colour.
TEST_F(BodiesCadFreeCad, GuiShowsEveryBodyNamedAndInItsColor) {
  require_gui();
  if (IsSkipped()) return;
  const fs::path folder = test::fresh_folder("bodies_step_freecad_gui");
  const Bodies bodies = three_bodies();
  write_bodies_cad(folder / "bodies.step", bodies.part);
  const nlohmann::json report =
      import_in_freecad(folder, folder / "bodies.step", FreecadRun::kGui, false);
  if (report.is_null()) return;
  EXPECT_TRUE(report["gui"].get<bool>());
  const auto objects = expect_bodies_arrived(report, bodies.expected);
  ASSERT_EQ(objects.size(), bodies.expected.size());
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const Rgb& want = bodies.expected[i].color;
    const auto shown = objects[i]["ShapeColor"].get<std::vector<double>>();
    ASSERT_EQ(shown.size(), 3u);
    // FreeCAD keeps colours as floats: 1/255 apart is another colour.
    EXPECT_NEAR(shown[0], want.r, 0.5 / 255.0) << bodies.expected[i].name;
    EXPECT_NEAR(shown[1], want.g, 0.5 / 255.0) << bodies.expected[i].name;
    EXPECT_NEAR(shown[2], want.b, 0.5 / 255.0) << bodies.expected[i].name;
    EXPECT_EQ(objects[i]["DiffuseColors"].size(), 1u) << "every face in the body's colour";
  }
}

// FreeCAD's default merges a STEP file's shapes into one compound named after
// the file, dropping their names and colours; its own STEP exports fare the
// same. The bodies must still all be there, valid, with their volumes.
TEST_F(BodiesCadFreeCad, GuiDefaultMergeKeepsEveryBodyAsAValidSolid) {
  require_gui();
  if (IsSkipped()) return;
  const fs::path folder = test::fresh_folder("bodies_step_freecad_merge");
  const Bodies bodies = three_bodies();
  write_bodies_cad(folder / "bodies.step", bodies.part);
  const nlohmann::json report = import_in_freecad(folder, folder / "bodies.step", FreecadRun::kGui);
  if (report.is_null()) return;
  EXPECT_TRUE(report["merge"].get<bool>());
  ASSERT_EQ(report["objects"].size(), 1u) << report.dump(1);
  const nlohmann::json& compound = report["objects"][0];
  EXPECT_TRUE(compound["isValid"].get<bool>());
  auto volumes = compound["SolidVolumes"].get<std::vector<double>>();
  ASSERT_EQ(volumes.size(), bodies.expected.size());
  std::vector<double> want;
  for (const Expected& e : bodies.expected) want.push_back(e.volume);
  std::sort(volumes.begin(), volumes.end());
  std::sort(want.begin(), want.end());
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(volumes[i], want[i], 1e-6 * want[i]);
}

}  // namespace
}  // namespace shotpaint
