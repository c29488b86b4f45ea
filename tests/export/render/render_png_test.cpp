#include "shotpaint/export/render/render_png.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <zlib.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "export/export_test_support.h"
#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

namespace fs = std::filesystem;

// ---- Our own PNG reader: chunks, CRCs, zlib, the five row filters ------------

struct Picture {
  int width = 0, height = 0;
  std::vector<std::array<int, 3>> pixels;  // row by row, top row first
  const std::array<int, 3>& at(int x, int y) const {
    return pixels[static_cast<std::size_t>(y) * width + x];
  }
};

std::uint32_t big_endian(const std::string& s, std::size_t at) {
  return (std::uint32_t(std::uint8_t(s[at])) << 24) |
         (std::uint32_t(std::uint8_t(s[at + 1])) << 16) |
         (std::uint32_t(std::uint8_t(s[at + 2])) << 8) | std::uint32_t(std::uint8_t(s[at + 3]));
}

int paeth(int a, int b, int c) {
  const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  return pa <= pb && pa <= pc ? a : (pb <= pc ? b : c);
}

Picture read_png(const fs::path& file) {
  const std::string bytes = test::read_text(file);
  if (bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) throw std::runtime_error("not a PNG");
  Picture picture;
  int depth = 0, color = -1, interlace = -1;
  std::string compressed;
  for (std::size_t at = 8;;) {
    if (at + 12 > bytes.size()) throw std::runtime_error("PNG ends without IEND");
    const std::uint32_t length = big_endian(bytes, at);
    const std::string type = bytes.substr(at + 4, 4);
    const std::string data = bytes.substr(at + 8, length);
    const uLong crc = crc32(0L, reinterpret_cast<const Bytef*>(bytes.data() + at + 4), length + 4);
    if (crc != big_endian(bytes, at + 8 + length)) throw std::runtime_error("bad CRC in " + type);
    if (type == "IHDR") {
      picture.width = static_cast<int>(big_endian(data, 0));
      picture.height = static_cast<int>(big_endian(data, 4));
      depth = std::uint8_t(data[8]);
      color = std::uint8_t(data[9]);
      interlace = std::uint8_t(data[12]);
    } else if (type == "IDAT") {
      compressed += data;
    } else if (type == "IEND") {
      break;
    }
    at += 12 + length;
  }
  if (depth != 8 || (color != 2 && color != 6) || interlace != 0) {
    throw std::runtime_error("PNG kind not read by this test: depth " + std::to_string(depth) +
                             ", colour " + std::to_string(color) + ", interlace " +
                             std::to_string(interlace));
  }
  const int channels = color == 2 ? 3 : 4;
  const std::size_t stride = static_cast<std::size_t>(picture.width) * channels;
  std::vector<unsigned char> raw((stride + 1) * picture.height);
  uLongf raw_size = raw.size();
  if (uncompress(raw.data(), &raw_size, reinterpret_cast<const Bytef*>(compressed.data()),
                 compressed.size()) != Z_OK ||
      raw_size != raw.size()) {
    throw std::runtime_error("PNG image data does not inflate to its size");
  }
  std::vector<int> previous(stride, 0), row(stride);
  for (int y = 0; y < picture.height; ++y) {
    const unsigned char* line = raw.data() + y * (stride + 1);
    const int filter = line[0];
    for (std::size_t i = 0; i < stride; ++i) {
      const int a = i >= std::size_t(channels) ? row[i - channels] : 0, b = previous[i];
      const int c = i >= std::size_t(channels) ? previous[i - channels] : 0;
      const int predictor = filter == 0   ? 0
                            : filter == 1 ? a
                            : filter == 2 ? b
                            : filter == 3 ? (a + b) / 2
                                          : paeth(a, b, c);
      if (filter > 4) throw std::runtime_error("bad PNG filter");
      row[i] = (line[1 + i] + predictor) & 0xff;
    }
    for (int x = 0; x < picture.width; ++x) {
      picture.pixels.push_back({row[x * channels], row[x * channels + 1], row[x * channels + 2]});
    }
    previous = row;
  }
  return picture;
}

// ---- Helpers -----------------------------------------------------------------

// Sets an environment variable for one scope and puts the old value back.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

RenderMesh cube(const Vec3& origin, const Rgb8& rgb) {
  RenderMesh mesh;
  mesh.mesh = test::make_box(origin, Vec3(1.0, 1.0, 1.0));
  mesh.rgb = rgb;
  return mesh;
}

const Rgb8 kRed{230, 20, 20};
const Rgb8 kBlue{20, 40, 230};

bool reddish(const std::array<int, 3>& p) {
  return p[0] >= 90 && p[0] >= p[1] + 60 && p[0] >= p[2] + 60;
}
bool bluish(const std::array<int, 3>& p) {
  return p[2] >= 90 && p[2] >= p[0] + 60 && p[2] >= p[1] + 30;
}

void expect_color(const std::array<int, 3>& pixel, const Rgb8& rgb, const std::string& where) {
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(pixel[k], rgb[k], 2) << where << " channel " << k;
}

// Mean column and row of the pixels `pick` chooses, and how many there are.
struct Spot {
  double x = 0.0, y = 0.0;
  int count = 0;
};
Spot spot(const Picture& picture, const std::function<bool(const std::array<int, 3>&)>& pick) {
  Spot s;
  for (int y = 0; y < picture.height; ++y) {
    for (int x = 0; x < picture.width; ++x) {
      if (!pick(picture.at(x, y))) continue;
      s.x += x;
      s.y += y;
      ++s.count;
    }
  }
  if (s.count > 0) {
    s.x /= s.count;
    s.y /= s.count;
  }
  return s;
}

#define REQUIRE_POVRAY() \
  if (!renderer_available()) GTEST_SKIP() << "povray is not installed"

// ---- Tests -------------------------------------------------------------------

TEST(RenderPng, RedCubeOnWhiteBackground) {
  REQUIRE_POVRAY();
  const fs::path folder = test::fresh_folder("render_png_cube");
  const fs::path temporary = test::fresh_folder("render_png_cube_tmpdir");
  const ScopedEnv tmpdir("TMPDIR", temporary.string());  // our scratch folder goes here
  RenderOptions options;
  options.width = 96;
  options.height = 64;
  const fs::path png = folder / "cube.png";
  render_png({cube(Vec3::Zero(), kRed)}, png, options);

  const Picture picture = read_png(png);
  EXPECT_EQ(picture.width, 96);
  EXPECT_EQ(picture.height, 64);
  ASSERT_EQ(picture.pixels.size(), 96u * 64u);
  const auto& centre = picture.at(48, 32);
  EXPECT_TRUE(reddish(centre)) << centre[0] << " " << centre[1] << " " << centre[2];
  expect_color(picture.at(0, 0), options.background, "top left");
  expect_color(picture.at(95, 0), options.background, "top right");
  expect_color(picture.at(0, 63), options.background, "bottom left");
  expect_color(picture.at(95, 63), options.background, "bottom right");
  // The cube fills a good part of the picture, and it is lit: its faces differ.
  const Spot red = spot(picture, reddish);
  EXPECT_GT(red.count, 96 * 64 / 5);
  EXPECT_LT(red.count, 96 * 64 * 9 / 10);
  int darkest = 255, brightest = 0;
  for (const auto& p : picture.pixels) {
    if (!reddish(p)) continue;
    darkest = std::min(darkest, p[0]);
    brightest = std::max(brightest, p[0]);
  }
  EXPECT_GT(brightest - darkest, 30);
  EXPECT_EQ(test::entry_count(folder), 1u);     // the picture, no temporaries
  EXPECT_EQ(test::entry_count(temporary), 0u);  // povray's folder is gone
}

TEST(RenderPng, BackgroundColorFromOptions) {
  REQUIRE_POVRAY();
  const fs::path png = test::fresh_folder("render_png_background") / "cube.png";
  RenderOptions options;
  options.width = 40;
  options.height = 30;
  options.antialias = false;
  options.background = {40, 70, 110};
  render_png({cube(Vec3::Zero(), kRed)}, png, options);
  const Picture picture = read_png(png);
  ASSERT_EQ(picture.width, 40);
  ASSERT_EQ(picture.height, 30);
  expect_color(picture.at(0, 0), options.background, "top left");
  expect_color(picture.at(39, 29), options.background, "bottom right");
  EXPECT_TRUE(reddish(picture.at(20, 15)));
}

// The camera looks along +y (from -y, slightly from above) with z up, so the
// world's +x is the picture's right and +z its top: a mirrored or upside-down
// camera puts the red cube on the wrong side of the blue one.
TEST(RenderPng, PictureIsNotMirroredOrUpsideDown) {
  REQUIRE_POVRAY();
  const fs::path folder = test::fresh_folder("render_png_sides");
  RenderOptions options;
  options.width = 120;
  options.height = 80;
  options.view_direction = Vec3(0.0, -2.0, 0.6);
  options.up = Vec3::UnitZ();

  render_png({cube(Vec3(-3.0, 0.0, 0.0), kRed), cube(Vec3::Zero(), kBlue)}, folder / "left.png",
             options);
  const Picture left = read_png(folder / "left.png");
  const Spot red_left = spot(left, reddish), blue_left = spot(left, bluish);
  ASSERT_GT(red_left.count, 100);
  ASSERT_GT(blue_left.count, 100);
  EXPECT_LT(red_left.x, blue_left.x - 0.2 * options.width);

  render_png({cube(Vec3(0.0, 0.0, 3.0), kRed), cube(Vec3::Zero(), kBlue)}, folder / "top.png",
             options);
  const Picture top = read_png(folder / "top.png");
  const Spot red_top = spot(top, reddish), blue_top = spot(top, bluish);
  ASSERT_GT(red_top.count, 100);
  ASSERT_GT(blue_top.count, 100);
  EXPECT_LT(red_top.y, blue_top.y - 0.2 * options.height);
}

TEST(RenderPng, PerFaceColorsShow) {
  REQUIRE_POVRAY();
  const fs::path png = test::fresh_folder("render_png_faces") / "faces.png";
  RenderMesh painted = cube(Vec3::Zero(), {128, 128, 128});
  // Triangles 2, 3 are the top (z = 1) face, which the default view sees.
  for (std::size_t t = 0; t < painted.mesh.triangles.size(); ++t) {
    painted.face_rgb.push_back(t == 2 || t == 3 ? kBlue : kRed);
  }
  RenderOptions options;
  options.width = 64;
  options.height = 48;
  render_png({painted}, png, options);
  const Picture picture = read_png(png);
  const Spot red = spot(picture, reddish), blue = spot(picture, bluish);
  EXPECT_GT(red.count, 100);
  EXPECT_GT(blue.count, 100);
  EXPECT_LT(blue.y, red.y);  // the top face is above the sides
}

// The message of the InvalidInputError `f` throws, or a note that it threw
// something else (or nothing).
template <class F>
std::string invalid_input_message(F&& f) {
  try {
    f();
  } catch (const InvalidInputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("(not InvalidInputError) ") + e.what();
  }
  return "(no error)";
}

TEST(RenderPng, BadOptionsAndMeshesAreRefusedNamingTheField) {
  const fs::path folder = test::fresh_folder("render_png_bad");
  const fs::path png = folder / "bad.png";
  const std::vector<RenderMesh> good = {cube(Vec3::Zero(), kRed)};
  const auto with = [](const std::function<void(RenderOptions&)>& change) {
    RenderOptions o;
    change(o);
    return o;
  };
  struct Case {
    std::vector<RenderMesh> meshes;
    RenderOptions options;
    std::string field;
  };
  RenderMesh no_triangles;
  RenderMesh wrong_colors = cube(Vec3::Zero(), kRed);
  wrong_colors.face_rgb.assign(5, kBlue);
  RenderMesh flat;
  flat.mesh.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)};
  flat.mesh.triangles = {{0, 1, 2}};
  RenderMesh nan_offset = cube(Vec3::Zero(), kRed);
  nan_offset.offset.x() = std::nan("");
  const double nan = std::nan("");
  const std::vector<Case> cases = {
      {good, with([](RenderOptions& o) { o.width = 15; }), "width"},
      {good, with([](RenderOptions& o) { o.height = 8193; }), "height"},
      {good, with([](RenderOptions& o) { o.view_direction = Vec3::Zero(); }), "view_direction"},
      {good, with([nan](RenderOptions& o) { o.view_direction.y() = nan; }), "view_direction"},
      {good, with([](RenderOptions& o) { o.up = o.view_direction * -3.0; }), "up"},
      {good, with([](RenderOptions& o) { o.up = Vec3::Zero(); }), "up"},
      {good, with([](RenderOptions& o) { o.crease_angle_deg = -1.0; }), "crease_angle_deg"},
      {good, with([](RenderOptions& o) { o.crease_angle_deg = 180.5; }), "crease_angle_deg"},
      {good, with([nan](RenderOptions& o) { o.crease_angle_deg = nan; }), "crease_angle_deg"},
      {good, with([](RenderOptions& o) { o.crease_angle_deg = INFINITY; }), "crease_angle_deg"},
      {{}, RenderOptions{}, "meshes"},
      {{no_triangles, no_triangles}, RenderOptions{}, "meshes"},
      {{cube(Vec3::Zero(), kRed), wrong_colors}, RenderOptions{}, "meshes[1].face_rgb"},
      {{flat}, RenderOptions{}, "meshes"},
      {{nan_offset}, RenderOptions{}, "meshes[0].offset"},
  };
  for (const Case& c : cases) {
    const std::string message =
        invalid_input_message([&] { render_png(c.meshes, png, c.options); });
    EXPECT_NE(message.find(c.field), std::string::npos) << c.field << ": " << message;
    EXPECT_EQ(message.find("(no"), std::string::npos) << message;
    EXPECT_FALSE(fs::exists(png)) << c.field;
  }
  EXPECT_EQ(test::entry_count(folder), 0u);
}

TEST(RenderPng, CreaseAngleBoundsAreAccepted) {
  REQUIRE_POVRAY();
  const fs::path folder = test::fresh_folder("render_png_crease");
  for (const double crease : {0.0, 180.0}) {
    RenderOptions options;
    options.width = 32;
    options.height = 24;
    options.crease_angle_deg = crease;
    const fs::path png = folder / ("crease_" + std::to_string(int(crease)) + ".png");
    render_png({cube(Vec3::Zero(), kRed)}, png, options);
    EXPECT_TRUE(reddish(read_png(png).at(16, 12))) << crease;
  }
}

// Floor pixels darkened by the key light's shadow: grey, darker than the
// (white) background, not the part's red.
int floor_shadow_pixels(const Picture& picture) {
  int count = 0;
  for (const auto& p : picture.pixels) {
    const bool grey = std::abs(p[0] - p[1]) <= 3 && std::abs(p[1] - p[2]) <= 3;
    if (grey && p[0] < 240 && p[0] > 100) ++count;
  }
  return count;
}

TEST(RenderPng, SmoothShadingKeepsTheFloorShadow) {
  REQUIRE_POVRAY();
  const fs::path folder = test::fresh_folder("render_png_floor_shadow");
  std::vector<int> shadow;
  for (const double crease : {0.0, 35.0}) {
    RenderOptions options;
    options.width = 160;
    options.height = 120;
    options.antialias = false;
    options.crease_angle_deg = crease;
    const fs::path png = folder / ("shadow_" + std::to_string(int(crease)) + ".png");
    render_png({cube(Vec3::Zero(), kRed)}, png, options);
    shadow.push_back(floor_shadow_pixels(read_png(png)));
  }
  EXPECT_GT(shadow[0], 160 * 120 / 100) << "flat shading shows the floor shadow";
  EXPECT_NEAR(shadow[1], shadow[0], shadow[0] / 10) << "and smooth shading the same one";
}

TEST(RenderPng, MissingPovrayIsAnIoErrorNamingIt) {
  const fs::path folder = test::fresh_folder("render_png_missing");
  const fs::path empty = test::fresh_folder("render_png_missing_path");
  const fs::path png = folder / "cube.png";
  {
    const ScopedEnv path("PATH", empty.string());
    EXPECT_FALSE(renderer_available());
    EXPECT_THROW(render_png({cube(Vec3::Zero(), kRed)}, png, {}), IoError);
    const std::string message =
        test::message_of([&] { render_png({cube(Vec3::Zero(), kRed)}, png, {}); });
    EXPECT_NE(message.find("povray"), std::string::npos) << message;
  }
  EXPECT_FALSE(fs::exists(png));
  EXPECT_EQ(test::entry_count(folder), 0u);
}

// A stand-in `povray` (a shell script) that fails like POV-Ray does on a bad
// scene, run in a scratch folder that holds the scene.
fs::path fake_povray(const fs::path& folder, const std::string& body) {
  const fs::path script = folder / "povray";
  std::ofstream(script) << "#!/bin/sh\n" << body;
  fs::permissions(script, fs::perms::owner_all);
  return script;
}

TEST(RenderPng, FailingPovrayIsAnIoErrorWithItsStatusAndLastErrorLine) {
  const fs::path folder = test::fresh_folder("render_png_fails");
  const fs::path bin = test::fresh_folder("render_png_fails_bin");
  const fs::path temporary = test::fresh_folder("render_png_fails_tmpdir");
  const fs::path png = folder / "cube.png";
  const ScopedEnv tmpdir("TMPDIR", temporary.string());
  const ScopedEnv path("PATH", bin.string());
  fake_povray(bin,
              "test -f scene.pov || exit 9\n"  // run in the folder holding the scene
              "echo 'Parsing scene.pov'\n"
              "echo \"File 'scene.pov' line 7: Parse Error: fake broken scene, its\" >&2\n"
              "echo ' message wrapped as POV-Ray does' >&2\n"
              "echo 'Fatal error in parser: Cannot parse input.' >&2\n"
              "echo 'Render failed' >&2\n"
              "exit 3\n");
  ASSERT_TRUE(renderer_available());
  const std::string message =
      test::message_of([&] { render_png({cube(Vec3::Zero(), kRed)}, png, {}); });
  EXPECT_NE(message.find("exit status 3"), std::string::npos) << message;
  EXPECT_NE(message.find("Parse Error: fake broken scene, its message wrapped as POV-Ray does"),
            std::string::npos)
      << message;
  EXPECT_THROW(render_png({cube(Vec3::Zero(), kRed)}, png, {}), IoError);
  EXPECT_FALSE(fs::exists(png));
  EXPECT_EQ(test::entry_count(folder), 0u);
  EXPECT_EQ(test::entry_count(temporary), 0u);

  // Exits 0 but writes no picture.
  fake_povray(bin, "echo 'all fine'\nexit 0\n");
  const std::string silent =
      test::message_of([&] { render_png({cube(Vec3::Zero(), kRed)}, png, {}); });
  EXPECT_NE(silent.find("no picture"), std::string::npos) << silent;
  EXPECT_FALSE(fs::exists(png));
  EXPECT_EQ(test::entry_count(temporary), 0u);
}

}  // namespace
}  // namespace shotpaint
