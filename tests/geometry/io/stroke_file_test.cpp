#include "shotpaint/geometry/io/stroke_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

std::filesystem::path tmp_path(const std::string& name) {
  return std::filesystem::path(SHOTPAINT_TEST_TMP) / name;
}

std::filesystem::path write_text(const std::string& name, const std::string& content) {
  const std::filesystem::path path = tmp_path(name);
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

constexpr const char* kGoodLine = R"({"stroke": 0, "t": 0.0, "p": [0, 0, 0], "r": 1.0, "m": 1})";

TEST(StrokeFileRead, ParsesStrokesAndSamples) {
  const auto path =
      write_text("strokes_good.jsonl",
                 "{\"stroke\": 7, \"t\": 0.0, \"p\": [1, 2, 3], \"r\": 2.0, \"m\": 1}\n"
                 "{\"stroke\": 7, \"t\": 0.5, \"p\": [1.5, 2, 3], \"r\": 2.5, \"m\": 1, "
                 "\"n\": [0, 0, -2]}\n"
                 "\n"
                 "   \r\n"
                 "{\"m\": 15, \"r\": 0.25, \"p\": [-1e3, 0.125, 4], \"t\": 3, \"stroke\": 2}\r\n");
  const std::vector<Stroke> strokes = read_strokes_jsonl(path);
  ASSERT_EQ(strokes.size(), 2u);
  EXPECT_EQ(strokes[0].id, 7);
  ASSERT_EQ(strokes[0].samples.size(), 2u);
  const StrokeSample& first = strokes[0].samples[0];
  EXPECT_EQ(first.t, 0.0);
  EXPECT_EQ(first.position, Vec3(1, 2, 3));
  EXPECT_EQ(first.radius, 2.0);
  EXPECT_EQ(first.material, 1);
  EXPECT_FALSE(first.force_direction.has_value());
  const StrokeSample& second = strokes[0].samples[1];
  EXPECT_EQ(second.t, 0.5);
  EXPECT_EQ(second.position, Vec3(1.5, 2, 3));
  EXPECT_EQ(second.radius, 2.5);
  ASSERT_TRUE(second.force_direction.has_value());
  EXPECT_NEAR((*second.force_direction - Vec3(0, 0, -1)).norm(), 0.0, 1e-15);  // normalised

  EXPECT_EQ(strokes[1].id, 2);
  ASSERT_EQ(strokes[1].samples.size(), 1u);
  EXPECT_EQ(strokes[1].samples[0].t, 3.0);
  EXPECT_EQ(strokes[1].samples[0].position, Vec3(-1000, 0.125, 4));
  EXPECT_EQ(strokes[1].samples[0].radius, 0.25);
  EXPECT_EQ(strokes[1].samples[0].material, 15);
}

TEST(StrokeFileRead, MissingTimeDefaultsToIndexWithinStroke) {
  const auto path = write_text("strokes_no_t.jsonl",
                               "{\"stroke\": 0, \"p\": [0, 0, 0], \"r\": 1, \"m\": 1}\n"
                               "{\"stroke\": 0, \"p\": [1, 0, 0], \"r\": 1, \"m\": 1}\n"
                               "{\"stroke\": 0, \"p\": [2, 0, 0], \"r\": 1, \"m\": 1}\n"
                               "{\"stroke\": 1, \"p\": [3, 0, 0], \"r\": 1, \"m\": 1}\n"
                               "{\"stroke\": 1, \"p\": [4, 0, 0], \"r\": 1, \"m\": 1}\n");
  const std::vector<Stroke> strokes = read_strokes_jsonl(path);
  ASSERT_EQ(strokes.size(), 2u);
  ASSERT_EQ(strokes[0].samples.size(), 3u);
  ASSERT_EQ(strokes[1].samples.size(), 2u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(strokes[0].samples[i].t, double(i));
  for (std::size_t i = 0; i < 2; ++i) EXPECT_EQ(strokes[1].samples[i].t, double(i));
}

TEST(StrokeFileRead, ExtremeForceDirectionsStillNormalise) {
  const auto path = write_text(
      "strokes_extreme_n.jsonl",
      "{\"stroke\": 0, \"p\": [0, 0, 0], \"r\": 1, \"m\": 1, \"n\": [1e-320, 0, 0]}\n"
      "{\"stroke\": 0, \"p\": [0, 0, 0], \"r\": 1, \"m\": 1, \"n\": [1e308, -1e308, 0]}\n");
  const std::vector<Stroke> strokes = read_strokes_jsonl(path);
  ASSERT_EQ(strokes.size(), 1u);
  ASSERT_EQ(strokes[0].samples.size(), 2u);
  EXPECT_LT((*strokes[0].samples[0].force_direction - Vec3(1, 0, 0)).norm(), 1e-15);
  EXPECT_LT((*strokes[0].samples[1].force_direction - Vec3(1, -1, 0).normalized()).norm(), 1e-15);
}

TEST(StrokeFileRead, HapticSessionFieldsAreAccepted) {
  const auto path = write_text(
      "session.jsonl",
      R"({"stroke": 3, "t": 0.25, "p": [1, 2, 3], "r": 0.5, "m": 2, "f": [0, 0, 1.5], "b": 1})"
      "\n");
  const std::vector<Stroke> strokes = read_strokes_jsonl(path);
  ASSERT_EQ(strokes.size(), 1u);
  ASSERT_EQ(strokes[0].samples.size(), 1u);
  EXPECT_EQ(strokes[0].samples[0].position, Vec3(1, 2, 3));
  EXPECT_EQ(strokes[0].samples[0].material, 2);
}

TEST(StrokeFileRead, EmptyFileHasNoStrokes) {
  EXPECT_TRUE(read_strokes_jsonl(write_text("strokes_empty.jsonl", "\n\n")).empty());
}

TEST(StrokeFileRead, MissingFileIsIoError) {
  EXPECT_THROW(read_strokes_jsonl(tmp_path("no_such_strokes.jsonl")), IoError);
}

struct BadLine {
  const char* label;
  std::string content;  // the whole file
  int line;             // the line the error must name
  const char* fragment;
};

class StrokeFileBadInput : public ::testing::TestWithParam<BadLine> {};

TEST_P(StrokeFileBadInput, ParseErrorNamesTheLine) {
  const BadLine& bad = GetParam();
  const auto path = write_text(std::string("strokes_") + bad.label + ".jsonl", bad.content);
  try {
    read_strokes_jsonl(path);
    FAIL() << "no ParseError";
  } catch (const ParseError& error) {
    EXPECT_EQ(error.file(), path.string());
    EXPECT_EQ(error.where(), "line " + std::to_string(bad.line)) << error.what();
    EXPECT_NE(std::string(error.what()).find("line " + std::to_string(bad.line)),
              std::string::npos);
    EXPECT_NE(std::string(error.what()).find(bad.fragment), std::string::npos) << error.what();
  }
}

// A file of good lines (stroke 0) with `bad` as line `at` (1-based).
std::string with_bad_line(const std::string& bad, int at, int total = 4) {
  std::string content;
  for (int line = 1; line <= total; ++line)
    content += (line == at ? bad : std::string(kGoodLine)) + "\n";
  return content;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, StrokeFileBadInput,
    ::testing::Values(
        BadLine{"malformed", with_bad_line(R"({"stroke": 0, "p": [0, 0, 0], "r": 1, "m": 1)", 3), 3,
                "malformed JSON"},
        BadLine{"nan_literal",
                with_bad_line(R"({"stroke": 0, "p": [0, 0, 0], "r": NaN, "m": 1})", 2), 2,
                "malformed JSON"},
        BadLine{"huge_exponent",
                with_bad_line(R"({"stroke": 0, "p": [0, 1e999, 0], "r": 1, "m": 1})", 4), 4,
                "number out of range: '1e999'"},
        BadLine{"huge_radius",
                with_bad_line(R"({"stroke": 0, "p": [0, 0, 0], "r": -1e999, "m": 1})", 1), 1,
                "number out of range: '-1e999'"},
        BadLine{"string_number",
                with_bad_line(R"({"stroke": 0, "p": [0, 0, 0], "r": "2.0", "m": 1})", 2), 2,
                "\"r\" must be a number"},
        BadLine{"string_coordinate",
                with_bad_line(R"({"stroke": 0, "p": [0, "0", 0], "r": 1, "m": 1})", 3), 3,
                "\"p\" must be a number"},
        BadLine{"short_position", with_bad_line(R"({"stroke": 0, "p": [0, 0], "r": 1, "m": 1})", 2),
                2, "list of 3 numbers"},
        BadLine{"radius_zero", with_bad_line(R"({"stroke": 0, "p": [0, 0, 0], "r": 0, "m": 1})", 3),
                3, "> 0"},
        BadLine{"radius_negative",
                with_bad_line(R"({"stroke": 0, "p": [0, 0, 0], "r": -0.5, "m": 1})", 4), 4, "> 0"},
        BadLine{"material_16",
                with_bad_line(R"({"stroke": 0, "p": [0, 0, 0], "r": 1, "m": 16})", 2), 2,
                "unknown material 16"},
        BadLine{"material_negative",
                with_bad_line(R"({"stroke": 0, "p": [0, 0, 0], "r": 1, "m": -1})", 2), 2,
                "unknown material -1"},
        BadLine{"material_fraction",
                with_bad_line(R"({"stroke": 0, "p": [0, 0, 0], "r": 1, "m": 1.5})", 2), 2,
                "integer"},
        BadLine{
            "zero_force",
            with_bad_line(R"({"stroke": 0, "p": [0, 0, 0], "r": 1, "m": 1, "n": [0, 0, 0]})", 3), 3,
            "must not be zero"},
        BadLine{
            "force_not_finite",
            with_bad_line(R"({"stroke": 0, "p": [0, 0, 0], "r": 1, "m": 1, "n": [0, 1e999, 0]})",
                          2),
            2, "number out of range"},
        BadLine{"missing_position", with_bad_line(R"({"stroke": 0, "r": 1, "m": 1})", 2), 2,
                "missing field \"p\""},
        BadLine{"missing_stroke", with_bad_line(R"({"p": [0, 0, 0], "r": 1, "m": 1})", 1), 1,
                "missing field \"stroke\""},
        BadLine{"stroke_not_integer",
                with_bad_line(R"({"stroke": "a", "p": [0, 0, 0], "r": 1, "m": 1})", 2), 2,
                "\"stroke\" must be an integer"},
        BadLine{"not_object", with_bad_line("[0, 1, 2]", 2), 2, "object"},
        BadLine{"unknown_field",
                with_bad_line(R"({"stroke": 0, "p": [0, 0, 0], "r": 1, "m": 1, "q": 2})", 2), 2,
                "unknown field \"q\""},
        BadLine{"session_force_short",
                with_bad_line(R"({"stroke": 0, "p": [0, 0, 0], "r": 1, "m": 1, "f": [0, 1]})", 2),
                2, "\"f\" must be a list of 3 numbers"},
        BadLine{"session_buttons_negative",
                with_bad_line(R"({"stroke": 0, "p": [0, 0, 0], "r": 1, "m": 1, "b": -1})", 3), 3,
                "buttons \"b\""},
        BadLine{"session_buttons_fraction",
                with_bad_line(R"({"stroke": 0, "p": [0, 0, 0], "r": 1, "m": 1, "b": 0.5})", 1), 1,
                "whole number"},
        BadLine{"time_decreases",
                std::string(R"({"stroke": 0, "t": 1.0, "p": [0, 0, 0], "r": 1, "m": 1})") + "\n" +
                    R"({"stroke": 0, "t": 0.5, "p": [0, 0, 0], "r": 1, "m": 1})" + "\n",
                2, "decreases"},
        BadLine{"stroke_reappears",
                std::string(kGoodLine) + "\n" + kGoodLine + "\n" +
                    R"({"stroke": 1, "p": [0, 0, 0], "r": 1, "m": 1})" + "\n" + kGoodLine + "\n",
                4, "reappears"},
        // Blank lines are skipped but still counted.
        BadLine{"after_blank_lines",
                std::string(kGoodLine) + "\n\n  \n" +
                    R"({"stroke": 0, "p": [0, 0, 0], "r": 0, "m": 1})" + "\n",
                4, "> 0"}),
    [](const ::testing::TestParamInfo<BadLine>& case_info) {
      return std::string(case_info.param.label);
    });

TEST(StrokeFileWrite, RoundTripIsExact) {
  std::vector<Stroke> strokes(3);
  strokes[0].id = 4;
  strokes[1].id = -2;
  strokes[2].id = 100000;
  double t = 0.1;
  for (int s = 0; s < 3; ++s) {
    for (int i = 0; i < 5 + s; ++i) {
      StrokeSample sample;
      sample.t = t;
      t += 1.0 / 3.0;
      sample.position = Vec3(1.0 / 7.0 * i, -123456.789 + s, 1e-300 * (i + 1));
      sample.radius = 0.35 + 0.1 * i;
      sample.material = static_cast<Material>((s * 5 + i) % 16);
      if (i % 2 == 1) sample.force_direction = Vec3(1.0, -2.0, 0.3 * i).normalized();
      strokes[s].samples.push_back(sample);
    }
  }
  const auto path = tmp_path("strokes_round_trip.jsonl");
  write_strokes_jsonl(path, strokes);
  const std::vector<Stroke> back = read_strokes_jsonl(path);
  ASSERT_EQ(back.size(), strokes.size());
  for (std::size_t s = 0; s < strokes.size(); ++s) {
    EXPECT_EQ(back[s].id, strokes[s].id);
    ASSERT_EQ(back[s].samples.size(), strokes[s].samples.size());
    for (std::size_t i = 0; i < strokes[s].samples.size(); ++i) {
      const StrokeSample& a = strokes[s].samples[i];
      const StrokeSample& b = back[s].samples[i];
      EXPECT_EQ(a.t, b.t);
      EXPECT_EQ(a.position, b.position);
      EXPECT_EQ(a.radius, b.radius);
      EXPECT_EQ(a.material, b.material);
      ASSERT_EQ(a.force_direction.has_value(), b.force_direction.has_value());
      if (a.force_direction) {
        EXPECT_LT((*a.force_direction - *b.force_direction).norm(), 1e-15);
      }
    }
  }
}

TEST(StrokeFileWrite, RejectsSamplesTheReaderWouldRejectAndLeavesNoFile) {
  const auto path = tmp_path("strokes_rejected.jsonl");
  std::filesystem::remove(path);
  StrokeSample good;
  good.radius = 1.0;
  good.material = 1;

  StrokeSample zero_radius = good;
  zero_radius.radius = 0.0;
  EXPECT_THROW(write_strokes_jsonl(path, {Stroke{0, {good, zero_radius}}}), InvalidInputError);
  StrokeSample bad_material = good;
  bad_material.material = 16;
  EXPECT_THROW(write_strokes_jsonl(path, {Stroke{0, {bad_material}}}), InvalidInputError);
  StrokeSample not_finite = good;
  not_finite.position.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(write_strokes_jsonl(path, {Stroke{0, {not_finite}}}), InvalidInputError);
  EXPECT_THROW(write_strokes_jsonl(path, {Stroke{0, {good}}, Stroke{0, {good}}}),
               InvalidInputError);
  EXPECT_FALSE(std::filesystem::exists(path));

  EXPECT_THROW(write_strokes_jsonl(tmp_path("no_such_folder") / "s.jsonl", {Stroke{0, {good}}}),
               IoError);
}

}  // namespace
}  // namespace shotpaint
