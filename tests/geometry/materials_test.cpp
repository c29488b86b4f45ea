#include "shotpaint/geometry/materials.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <string>

#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

std::filesystem::path write_text(const std::string& name, const std::string& content) {
  const std::filesystem::path path = std::filesystem::path(SHOTPAINT_TEST_TMP) / name;
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

double rgb_distance(const std::array<std::uint8_t, 3>& a, const std::array<std::uint8_t, 3>& b) {
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) sum += (double(a[i]) - double(b[i])) * (double(a[i]) - double(b[i]));
  return std::sqrt(sum);
}

// Runs the reader on `content` and returns the ParseError it must throw.
ParseError expect_parse_error(const std::string& name, const std::string& content) {
  const std::filesystem::path path = write_text(name, content);
  try {
    read_materials_json(path);
  } catch (const ParseError& error) {
    EXPECT_EQ(error.file(), path.string());
    return error;
  }
  ADD_FAILURE() << "no ParseError for " << content;
  return ParseError("", "", "");
}

TEST(MaterialsDefaults, BaseIsGreyAndIdsMatchSlots) {
  const MaterialTable table;
  EXPECT_EQ(table.at(0).name, "Base");
  const auto base = table.at(0).rgb;
  EXPECT_EQ(base[0], base[1]);
  EXPECT_EQ(base[1], base[2]);
  EXPECT_GT(base[0], 90);
  EXPECT_LT(base[0], 170);
  for (int id = 0; id < kMaterialCount; ++id) EXPECT_EQ(table.all()[id].id, id);
}

TEST(MaterialsDefaults, NamesAndColoursAreDistinct) {
  const MaterialTable table;
  std::set<std::string> names;
  for (const MaterialInfo& info : table.all()) {
    EXPECT_FALSE(info.name.empty());
    names.insert(info.name);
  }
  EXPECT_EQ(names.size(), static_cast<std::size_t>(kMaterialCount));
  EXPECT_EQ(table.at(1).name, "Paint 1");
  EXPECT_EQ(table.at(15).name, "Paint 15");

  double closest = 1e9;
  for (int a = 0; a < kMaterialCount; ++a) {
    for (int b = a + 1; b < kMaterialCount; ++b) {
      closest = std::min(closest, rgb_distance(table.at(a).rgb, table.at(b).rgb));
    }
  }
  EXPECT_GE(closest, 80.0) << "two default colours are too alike";
}

TEST(MaterialsTable, RejectsIdsOutsideRange) {
  MaterialTable table;
  EXPECT_THROW(table.at(16), InvalidInputError);
  MaterialInfo info;
  info.id = 16;
  info.name = "x";
  EXPECT_THROW(table.set(info), InvalidInputError);
  info.id = 5;
  info.rgb = {1, 2, 3};
  table.set(info);
  EXPECT_EQ(table.at(5).name, "x");
  EXPECT_EQ(table.at(5).rgb[2], 3);
}

TEST(MaterialsHexColor, ParsesCaseInsensitiveAndRoundTrips) {
  const std::array<std::uint8_t, 3> expected{0x20, 0x60, 0xc0};
  EXPECT_EQ(parse_hex_color("#2060c0"), expected);
  EXPECT_EQ(parse_hex_color("#2060C0"), expected);
  EXPECT_EQ(format_hex_color(expected), "#2060c0");
  const MaterialTable table;
  for (const MaterialInfo& info : table.all()) {
    EXPECT_EQ(parse_hex_color(format_hex_color(info.rgb)), info.rgb);
  }
}

TEST(MaterialsHexColor, RejectsMalformed) {
  for (const std::string bad :
       {"", "2060c0", "#2060c", "#2060c00", "#20g0c0", " #2060c0", "#-20600", "rgb(1,2,3)"}) {
    EXPECT_THROW(parse_hex_color(bad), InvalidInputError) << bad;
  }
}

TEST(MaterialsJson, OverridesOnlyListedMaterials) {
  const auto path = write_text("materials_good.json",
                               R"([{"id": 2, "name": "TPE grip", "color": "#2060C0"},
                                   {"id": 0, "name": "PLA body", "color": "#101010"}])");
  const MaterialTable table = read_materials_json(path);
  const MaterialTable defaults;
  EXPECT_EQ(table.at(2).name, "TPE grip");
  EXPECT_EQ(table.at(2).rgb, parse_hex_color("#2060c0"));
  EXPECT_EQ(table.at(0).name, "PLA body");
  EXPECT_EQ(table.at(0).rgb, parse_hex_color("#101010"));
  EXPECT_EQ(table.at(1).name, defaults.at(1).name);
  EXPECT_EQ(table.at(15).rgb, defaults.at(15).rgb);
}

TEST(MaterialsJson, EmptyListGivesDefaults) {
  const MaterialTable table = read_materials_json(write_text("materials_empty.json", " [ ] "));
  EXPECT_EQ(table.at(7).name, MaterialTable().at(7).name);
}

TEST(MaterialsJson, SyntaxErrorNamesTheByte) {
  const std::string content = R"([{"id": 1, "name": "A", "color": "#ffffff"},, {"id": 2}])";
  const std::size_t bad = content.find(",,") + 1;  // the second comma
  const ParseError error = expect_parse_error("materials_syntax.json", content);
  // nlohmann counts bytes from 1, so the offending byte at index i is "byte i+1".
  EXPECT_EQ(error.where(), "byte " + std::to_string(bad + 1));
}

TEST(MaterialsJson, TruncatedFileNamesTheByte) {
  const std::string content = R"([{"id": 1, "name": "A")";
  const ParseError error = expect_parse_error("materials_truncated.json", content);
  EXPECT_EQ(error.where(), "byte " + std::to_string(content.size() + 1));
}

TEST(MaterialsJson, OverflowingNumberNamesItsByte) {
  const std::string content = R"([{"id": 1, "name": "A", "color": "#ffffff"}, {"id": 1e999}])";
  const ParseError error = expect_parse_error("materials_overflow.json", content);
  EXPECT_EQ(error.where(), "byte " + std::to_string(content.find("1e999") + 1));
  EXPECT_NE(std::string(error.what()).find("out of range"), std::string::npos);
}

TEST(MaterialsJson, NotAList) {
  const ParseError error = expect_parse_error("materials_object.json",
                                              R"(  {"id": 1, "name": "A", "color": "#ffffff"})");
  EXPECT_EQ(error.where(), "byte 3");
  EXPECT_NE(std::string(error.what()).find("list"), std::string::npos);
}

struct BadEntry {
  const char* label;
  const char* content;
  const char* where;
  const char* fragment;
};

class MaterialsJsonBadEntry : public ::testing::TestWithParam<BadEntry> {};

TEST_P(MaterialsJsonBadEntry, NamesTheEntry) {
  const BadEntry& bad = GetParam();
  const ParseError error =
      expect_parse_error(std::string("materials_") + bad.label + ".json", bad.content);
  EXPECT_EQ(error.where(), bad.where) << error.what();
  EXPECT_NE(std::string(error.what()).find(bad.fragment), std::string::npos) << error.what();
}

INSTANTIATE_TEST_SUITE_P(
    Cases, MaterialsJsonBadEntry,
    ::testing::Values(BadEntry{"unknown_id", R"([{"id": 1, "name": "A", "color": "#ffffff"},
                                  {"id": 16, "name": "B", "color": "#000000"}])",
                               "entry 1", "unknown material id 16"},
                      BadEntry{"negative_id", R"([{"id": -1, "name": "A", "color": "#ffffff"}])",
                               "entry 0", "unknown material id -1"},
                      BadEntry{"fractional_id", R"([{"id": 1.5, "name": "A", "color": "#ffffff"}])",
                               "entry 0", "integer"},
                      BadEntry{"duplicate_id", R"([{"id": 3, "name": "A", "color": "#ffffff"},
                                    {"id": 4, "name": "B", "color": "#ffffff"},
                                    {"id": 3, "name": "C", "color": "#000000"}])",
                               "entry 2", "duplicate material id 3"},
                      BadEntry{"bad_colour", R"([{"id": 3, "name": "A", "color": "#12345"}])",
                               "entry 0", "#12345"},
                      BadEntry{"colour_not_string", R"([{"id": 3, "name": "A", "color": 255}])",
                               "entry 0", "color"},
                      BadEntry{"missing_name", R"([{"id": 3, "color": "#123456"}])", "entry 0",
                               "missing field \"name\""},
                      BadEntry{"missing_color", R"([{"id": 3, "name": "A"}])", "entry 0",
                               "missing field \"color\""},
                      BadEntry{"empty_name", R"([{"id": 3, "name": "", "color": "#123456"}])",
                               "entry 0", "empty"},
                      BadEntry{
                          "unknown_field",
                          R"([{"id": 3, "name": "A", "colour": "#123456", "color": "#123456"}])",
                          "entry 0", "colour"},
                      BadEntry{"not_object", R"([{"id": 3, "name": "A", "color": "#123456"}, 7])",
                               "entry 1", "object"}),
    [](const ::testing::TestParamInfo<BadEntry>& case_info) {
      return std::string(case_info.param.label);
    });

TEST(MaterialsJson, MissingFileIsIoError) {
  EXPECT_THROW(
      read_materials_json(std::filesystem::path(SHOTPAINT_TEST_TMP) / "no_such_materials.json"),
      IoError);
}

}  // namespace
}  // namespace shotpaint
