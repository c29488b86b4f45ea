#include "shotpaint/export/split/split_options.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

template <class F>
std::string refusal(F&& f) {
  try {
    f();
  } catch (const InvalidInputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InvalidInputError";
  return "";
}

Box3 box(double x, double y, double z) {
  Box3 b;
  b.extend(Vec3::Zero());
  b.extend(Vec3(x, y, z));
  return b;
}

TEST(SplitMode, NamesReadBackAsTheirModes) {
  EXPECT_EQ(split_mode_names(), (std::vector<std::string>{"skin", "cut"}));
  for (const std::string& name : split_mode_names()) {
    EXPECT_EQ(split_mode_name(parse_split_mode(name)), name);
  }
  EXPECT_EQ(parse_split_mode("skin"), SplitMode::kSkin);
  EXPECT_EQ(parse_split_mode("cut"), SplitMode::kCut);
}

TEST(SplitMode, AnythingElseIsRefusedByTheCallersName) {
  for (const char* bad : {"melt", "", "Skin", "skin ", "cut-through"}) {
    const std::string m = refusal([&] { parse_split_mode(bad, "--mode"); });
    EXPECT_EQ(m.rfind("--mode: \"" + std::string(bad) + "\"", 0), 0u) << m;
    EXPECT_NE(m.find("neither skin nor cut"), std::string::npos) << m;
  }
  EXPECT_EQ(refusal([] { parse_split_mode("x"); }).rfind("mode: ", 0), 0u);
  EXPECT_THROW(split_mode_name(static_cast<SplitMode>(7)), InvalidInputError);
}

TEST(CutSurface, NamesReadBackAsTheirSurfacesAndAutoIsTheDefault) {
  EXPECT_EQ(cut_surface_names(), (std::vector<std::string>{"auto", "sweep", "span"}));
  for (const std::string& name : cut_surface_names()) {
    EXPECT_EQ(cut_surface_name(parse_cut_surface(name)), name);
  }
  EXPECT_EQ(parse_cut_surface("span"), CutSurface::kSpan);
  EXPECT_EQ(SplitOptions{}.surface, CutSurface::kAuto);
}

TEST(CutSurface, AnythingElseIsRefusedWithTheChoices) {
  for (const char* bad : {"plate", "", "Span", "sweep "}) {
    const std::string m = refusal([&] { parse_cut_surface(bad, "--surface"); });
    EXPECT_EQ(m, "--surface: \"" + std::string(bad) + "\" is not one of auto, sweep, span");
  }
  SplitOptions o;
  o.surface = static_cast<CutSurface>(9);
  EXPECT_THROW(check_split_options(o, box(10, 10, 10), "split"), InvalidInputError);
}

TEST(SplitThickness, OnlyPositiveFiniteLengths) {
  for (double t : {1e-9, 0.5, 1.5, 100.0}) EXPECT_NO_THROW(check_thickness(t, "thickness")) << t;
  for (double t : {0.0, -1.0, -0.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    const std::string m = refusal([&] { check_thickness(t, "--thickness"); });
    EXPECT_EQ(m.rfind("--thickness: the skin thickness", 0), 0u) << t << ": " << m;
  }
}

TEST(SplitThickness, ASkinMustBeThinnerThanThePartsSmallestExtent) {
  const Box3 part = box(100, 40, 10);
  EXPECT_NO_THROW(check_skin_fits(9.99, part, "split"));
  for (double t : {10.0, 25.0}) {
    const std::string m = refusal([&] { check_skin_fits(t, part, "split"); });
    EXPECT_NE(m.find("does not fit"), std::string::npos) << m;
    EXPECT_NE(m.find("thickness"), std::string::npos) << m;
    EXPECT_NE(m.find(" 10"), std::string::npos) << m;  // names the extent
  }
  EXPECT_THROW(check_skin_fits(1.0, Box3{}, "split"), InvalidInputError);  // an empty part
}

TEST(SplitDirection, AUserDirectionIsFiniteNotZeroAndNormalised) {
  const Vec3 d = user_direction(Vec3(0, 3, 4), "direction");
  EXPECT_NEAR(d.norm(), 1.0, 1e-15);
  EXPECT_NEAR(d.y(), 0.6, 1e-15);
  for (const Vec3& bad : {Vec3(0, 0, 0), Vec3(std::nan(""), 0, 1),
                          Vec3(0, std::numeric_limits<double>::infinity(), 0)}) {
    const std::string m = refusal([&] { user_direction(bad, "--direction"); });
    EXPECT_EQ(m.rfind("--direction: ", 0), 0u) << m;
    EXPECT_NE(m.find("is not a direction"), std::string::npos) << m;
  }
}

TEST(SplitOptions, CheckedAsBothSplitsCheckThem) {
  const Box3 part = box(50, 20, 8);
  SplitOptions o;
  EXPECT_NO_THROW(check_split_options(o, part, "split"));  // the defaults
  o.thickness = 8.0;
  EXPECT_NE(refusal([&] { check_split_options(o, part, "split"); }).find("does not fit"),
            std::string::npos);
  o.mode = SplitMode::kCut;  // a cut is no skin: any positive thickness
  EXPECT_NO_THROW(check_split_options(o, part, "split"));
  o.thickness = -1.0;
  EXPECT_NE(refusal([&] { check_split_options(o, part, "split"); }).find("thickness"),
            std::string::npos);
  o.thickness = 1.0;
  o.direction = Vec3(0, 0, std::nan(""));
  EXPECT_NE(refusal([&] { check_split_options(o, part, "split"); }).find("direction"),
            std::string::npos);
  o.direction = Vec3::Zero();  // zero: each region's mean normal
  EXPECT_NO_THROW(check_split_options(o, part, "split"));
  o.mode = static_cast<SplitMode>(9);
  EXPECT_THROW(check_split_options(o, part, "split"), InvalidInputError);
}

TEST(SplitOptions, StepsReachTheCallbackWhenThereIsOne) {
  SplitOptions o;
  EXPECT_NO_THROW(report_step(o, "nobody listens"));
  std::vector<std::string> heard;
  o.on_step = [&](const std::string& s) { heard.push_back(s); };
  report_step(o, "a");
  report_step(o, "b");
  EXPECT_EQ(heard, (std::vector<std::string>{"a", "b"}));
  o.on_step = [](const std::string&) { throw std::runtime_error("cancelled"); };
  EXPECT_THROW(report_step(o, "c"), std::runtime_error);
}

}  // namespace
}  // namespace shotpaint
