#include "shotpaint/geometry/io/materials_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

std::filesystem::path write_text(const std::string& name, const std::string& content) {
  const std::filesystem::path path = std::filesystem::path(SHOTPAINT_TEST_TMP) / name;
  std::ofstream(path, std::ios::binary) << content;
  return path;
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

TEST(MaterialsJson, WrittenListReadsBackTheSame) {
  MaterialTable table;
  table.set({1, "TPE grip", {32, 96, 192}});
  table.set({3, "Soft \"touch\"", {1, 2, 3}});
  const auto path = std::filesystem::path(SHOTPAINT_TEST_TMP) / "materials_written.json";
  write_materials_json(path, table, 3);
  const MaterialTable back = read_materials_json(path);
  for (Material m = 0; m < kMaterialCount; ++m) {
    EXPECT_EQ(back.at(m).name, table.at(m).name) << int{m};
    EXPECT_EQ(back.at(m).rgb, table.at(m).rgb) << int{m};
  }
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"id\": 3"), std::string::npos);
  EXPECT_EQ(text.find("\"id\": 4"), std::string::npos);  // only 0..last
}

TEST(MaterialsJson, WritingBeyondTheLastMaterialIsRefusedAndWritesNothing) {
  const auto path = std::filesystem::path(SHOTPAINT_TEST_TMP) / "materials_refused.json";
  std::filesystem::remove(path);
  EXPECT_THROW(write_materials_json(path, MaterialTable{}, kMaterialCount), InvalidInputError);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_THROW(
      write_materials_json(std::filesystem::path(SHOTPAINT_TEST_TMP) / "no_such_dir" / "m.json",
                           MaterialTable{}, 2),
      IoError);
}

}  // namespace
}  // namespace shotpaint
