#include "shotpaint/export/formats/curve_files.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>

#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

namespace fs = std::filesystem;

// A fresh, empty folder per test so "nothing left behind" can be checked by listing it.
fs::path fresh_folder(const std::string& name) {
  const fs::path folder = fs::path(SHOTPAINT_TEST_TMP) / ("curve_files_" + name);
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

std::size_t entry_count(const fs::path& folder) {
  return static_cast<std::size_t>(
      std::distance(fs::directory_iterator(folder), fs::directory_iterator()));
}

ExportCurve circle_curve(int samples, double radius, const Vec3& center) {
  ExportCurve curve;
  curve.closed = true;
  for (int i = 0; i < samples; ++i) {
    const double angle = 2.0 * std::numbers::pi * i / samples;
    curve.points.push_back(center + radius * Vec3(std::cos(angle), std::sin(angle), 0.0));
  }
  return curve;
}

ExportCurve open_zigzag() {
  ExportCurve curve;
  curve.points = {Vec3(0.1, 0.2, 0.3), Vec3(1.0 / 3.0, 2.0, -0.7), Vec3(std::sqrt(2.0), 1e-9, 5.5),
                  Vec3(-4.25, 3.0, 1.0)};
  return curve;
}

std::vector<ExportCurve> sample_curves() {
  ExportCurve circle = circle_curve(37, 2.5, Vec3(1.0, -2.0, 0.25));
  circle.left = 0;
  circle.right = 3;
  circle.max_surface_distance = 0.0123456789012345;
  circle.max_raw_distance = 0.1 / 3.0;
  ExportCurve zigzag = open_zigzag();
  zigzag.left = 2;
  zigzag.right = 15;
  zigzag.max_surface_distance = 1e-12;
  zigzag.max_raw_distance = 7.0;
  return {circle, zigzag};
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

double parse_double(const std::string& text) {
  double value = 0.0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  EXPECT_EQ(result.ec, std::errc()) << text;
  EXPECT_EQ(result.ptr, text.data() + text.size()) << text;
  return value;
}

TEST(CurveFiles, LengthIncludesClosingSegmentOnlyWhenClosed) {
  ExportCurve square;
  square.points = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(2, 2, 0), Vec3(0, 2, 0)};
  square.closed = false;
  EXPECT_DOUBLE_EQ(curve_length(square), 6.0);
  square.closed = true;
  EXPECT_DOUBLE_EQ(curve_length(square), 8.0);

  // A regular n-gon inscribed in radius r has perimeter 2 n r sin(pi / n).
  const ExportCurve circle = circle_curve(50, 3.0, Vec3(5, 6, 7));
  EXPECT_NEAR(curve_length(circle), 2.0 * 50 * 3.0 * std::sin(std::numbers::pi / 50), 1e-12);

  ExportCurve single;
  single.points = {Vec3(1, 1, 1)};
  single.closed = true;
  EXPECT_EQ(curve_length(single), 0.0);
}

TEST(CurveFiles, JsonRoundTripKeepsEveryValue) {
  const fs::path folder = fresh_folder("json");
  const fs::path path = folder / "curves.json";
  const auto curves = sample_curves();
  write_curves_json(path, curves);

  const nlohmann::json root = nlohmann::json::parse(read_text(path));
  ASSERT_TRUE(root.contains("curves"));
  const auto& list = root.at("curves");
  ASSERT_EQ(list.size(), curves.size());
  for (std::size_t c = 0; c < curves.size(); ++c) {
    SCOPED_TRACE(c);
    const auto& entry = list.at(c);
    const auto& curve = curves[c];
    EXPECT_EQ(entry.at("closed").get<bool>(), curve.closed);
    EXPECT_EQ(entry.at("materials").at(0).get<int>(), int{curve.left});
    EXPECT_EQ(entry.at("materials").at(1).get<int>(), int{curve.right});
    EXPECT_EQ(entry.at("max_surface_distance").get<double>(), curve.max_surface_distance);
    EXPECT_EQ(entry.at("max_raw_distance").get<double>(), curve.max_raw_distance);
    EXPECT_EQ(entry.at("length").get<double>(), curve_length(curve));
    const auto& points = entry.at("points");
    ASSERT_EQ(points.size(), curve.points.size());  // closed curves do not repeat the first point
    for (std::size_t i = 0; i < points.size(); ++i) {
      ASSERT_EQ(points.at(i).size(), 3u);
      for (int k = 0; k < 3; ++k) EXPECT_EQ(points.at(i).at(k).get<double>(), curve.points[i][k]);
    }
  }
  // The closed circle's stored length contains the closing chord, the open one's does not.
  const double circle_chord = (curves[0].points.front() - curves[0].points.back()).norm();
  EXPECT_NEAR(list.at(0).at("length").get<double>(),
              2.0 * 37 * 2.5 * std::sin(std::numbers::pi / 37), 1e-12);
  EXPECT_GT(circle_chord, 0.1);
  double open_sum = 0.0;
  for (std::size_t i = 1; i < curves[1].points.size(); ++i) {
    open_sum += (curves[1].points[i] - curves[1].points[i - 1]).norm();
  }
  EXPECT_NEAR(list.at(1).at("length").get<double>(), open_sum, 1e-12);
  EXPECT_EQ(entry_count(folder), 1u);
}

TEST(CurveFiles, JsonWritesAnEmptyList) {
  const fs::path path = fresh_folder("json_empty") / "none.json";
  write_curves_json(path, {});
  const nlohmann::json root = nlohmann::json::parse(read_text(path));
  ASSERT_TRUE(root.at("curves").is_array());
  EXPECT_TRUE(root.at("curves").empty());
}

TEST(CurveFiles, ObjHasOneVertexPerPointAndClosesLoops) {
  const fs::path folder = fresh_folder("obj");
  const fs::path path = folder / "curves.obj";
  const auto curves = sample_curves();
  write_curves_obj(path, curves);

  std::vector<Vec3> vertices;
  std::vector<std::vector<long>> lines;
  std::vector<std::string> objects;
  std::istringstream in(read_text(path));
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string tag;
    fields >> tag;
    if (tag == "v") {
      std::string x, y, z;
      fields >> x >> y >> z;
      vertices.emplace_back(parse_double(x), parse_double(y), parse_double(z));
    } else if (tag == "l") {
      lines.emplace_back();
      long index = 0;
      while (fields >> index) lines.back().push_back(index);
    } else if (tag == "o") {
      std::string name;
      fields >> name;
      objects.push_back(name);
    }
  }
  std::size_t total = 0;
  for (const auto& curve : curves) total += curve.points.size();
  ASSERT_EQ(vertices.size(), total);
  ASSERT_EQ(lines.size(), curves.size());
  ASSERT_EQ(objects.size(), curves.size());
  EXPECT_NE(objects[0], objects[1]);
  EXPECT_NE(objects[0].find("m3"), std::string::npos);
  EXPECT_NE(objects[1].find("m15"), std::string::npos);

  long first = 1;
  for (std::size_t c = 0; c < curves.size(); ++c) {
    SCOPED_TRACE(c);
    const auto& curve = curves[c];
    const auto& record = lines[c];
    const std::size_t n = curve.points.size();
    ASSERT_EQ(record.size(), curve.closed ? n + 1 : n);
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_EQ(record[i], first + static_cast<long>(i));
      EXPECT_EQ(vertices[static_cast<std::size_t>(record[i] - 1)],
                curve.points[i]);  // exact round trip
    }
    if (curve.closed) {
      EXPECT_EQ(record.back(), record.front());
    }
    first += static_cast<long>(n);
  }
}

TEST(CurveFiles, ObjRejectsCurveWithOnePointAndLeavesNoFile) {
  const fs::path folder = fresh_folder("obj_bad");
  auto curves = sample_curves();
  ExportCurve lonely;
  lonely.points = {Vec3(1, 2, 3)};
  curves.push_back(lonely);
  EXPECT_THROW(write_curves_obj(folder / "bad.obj", curves), InvalidInputError);
  EXPECT_EQ(entry_count(folder), 0u);
}

TEST(CurveFiles, NonFinitePointIsRejectedByBothWriters) {
  const fs::path folder = fresh_folder("nan");
  auto curves = sample_curves();
  curves[1].points[2].y() = std::nan("");
  EXPECT_THROW(write_curves_json(folder / "bad.json", curves), InvalidInputError);
  curves[1].points[2].y() = INFINITY;
  EXPECT_THROW(write_curves_obj(folder / "bad.obj", curves), InvalidInputError);
  EXPECT_EQ(entry_count(folder), 0u);
}

TEST(CurveFiles, MissingFolderIsIoError) {
  const fs::path missing = fresh_folder("missing") / "no" / "such" / "folder";
  EXPECT_THROW(write_curves_json(missing / "c.json", sample_curves()), IoError);
  EXPECT_THROW(write_curves_obj(missing / "c.obj", sample_curves()), IoError);
}

TEST(CurveFiles, TargetThatIsAFolderIsIoErrorAndFolderSurvives) {
  const fs::path folder = fresh_folder("target_folder");
  const fs::path target = folder / "taken";
  fs::create_directory(target);
  fs::create_directory(target / "inner");  // a non-empty folder cannot be renamed over
  EXPECT_THROW(write_curves_json(target, sample_curves()), IoError);
  EXPECT_TRUE(fs::is_directory(target / "inner"));
  EXPECT_EQ(entry_count(folder), 1u);  // no temporary left beside it
}

}  // namespace
}  // namespace shotpaint
