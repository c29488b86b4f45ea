#include "shotpaint/geometry/materials.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

double rgb_distance(const std::array<std::uint8_t, 3>& a, const std::array<std::uint8_t, 3>& b) {
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) sum += (double(a[i]) - double(b[i])) * (double(a[i]) - double(b[i]));
  return std::sqrt(sum);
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

TEST(MaterialsDefaults, NamesAndColorsAreDistinct) {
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
}  // namespace
}  // namespace shotpaint
