#include "shotpaint/export/render/pov_scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "export/export_test_support.h"
#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

// ---- Reading the scene text back (our own small reader, not POV-Ray's) -------

// The text after `key` in `text`, from `from` on; fails the test if absent.
std::size_t find_after(const std::string& text, const std::string& key, std::size_t from = 0) {
  const std::size_t at = text.find(key, from);
  if (at == std::string::npos) throw std::runtime_error("scene has no \"" + key + "\"");
  return at + key.size();
}

Vec3 vector_at(const std::string& text, std::size_t at) {
  const std::size_t open = text.find('<', at);
  Vec3 v;
  char* end = nullptr;
  const char* p = text.c_str() + open + 1;
  for (int k = 0; k < 3; ++k) {
    v[k] = std::strtod(p, &end);
    if (end == p) throw std::runtime_error("bad vector at " + std::to_string(open));
    p = end + 1;  // skip ',' or '>'
  }
  return v;
}

double number_at(const std::string& text, std::size_t at) {
  return std::strtod(text.c_str() + at, nullptr);
}

// The <...> items of the block `keyword { count, <...>, ... }` and the number
// after each (the texture index in face_indices), with the declared count.
struct Block {
  long declared = -1;
  std::vector<Vec3> items;
  std::vector<long> after;  // -1 when no number follows an item
};

Block read_block(const std::string& mesh, const std::string& keyword) {
  Block block;
  std::size_t at = find_after(mesh, keyword + " {");
  const std::size_t close = mesh.find('}', at);
  block.declared = std::strtol(mesh.c_str() + at, nullptr, 10);
  for (;;) {
    const std::size_t open = mesh.find('<', at);
    if (open == std::string::npos || open > close) break;
    block.items.push_back(vector_at(mesh, open));
    at = mesh.find('>', open) + 1;
    std::size_t next = at;
    while (next < close && (mesh[next] == ',' || mesh[next] == ' ')) ++next;
    block.after.push_back(next < close && std::isdigit(static_cast<unsigned char>(mesh[next]))
                              ? std::strtol(mesh.c_str() + next, nullptr, 10)
                              : -1);
  }
  return block;
}

struct ParsedMesh {
  std::vector<Vec3> vertices;
  std::vector<Tri> faces;
  std::vector<long> face_texture;
  std::vector<Rgb8> textures;  // texture_list's colours, or the one pigment
  bool has_texture_list = false;
  Vec3 translate = Vec3::Zero();
  // Smooth shading; both empty when the mesh has no normal_vectors.
  std::vector<Vec3> normals;
  std::vector<Tri> normal_faces;
};

Tri tri_of(const Vec3& v) {
  return {static_cast<std::uint32_t>(v.x()), static_cast<std::uint32_t>(v.y()),
          static_cast<std::uint32_t>(v.z())};
}

Rgb8 rgb_at(const std::string& text, std::size_t at) {
  const Vec3 c = vector_at(text, at) * 255.0;
  return {static_cast<std::uint8_t>(std::lround(c.x())),
          static_cast<std::uint8_t>(std::lround(c.y())),
          static_cast<std::uint8_t>(std::lround(c.z()))};
}

std::vector<ParsedMesh> parse_meshes(const std::string& scene) {
  std::vector<ParsedMesh> meshes;
  for (std::size_t at = scene.find("mesh2 {"); at != std::string::npos;) {
    const std::size_t next = scene.find("mesh2 {", at + 1);
    const std::string text =
        scene.substr(at, next == std::string::npos ? std::string::npos : next - at);
    ParsedMesh mesh;
    const Block vertices = read_block(text, "vertex_vectors");
    EXPECT_EQ(vertices.declared, static_cast<long>(vertices.items.size()));
    mesh.vertices = vertices.items;
    const Block faces = read_block(text, "face_indices");
    EXPECT_EQ(faces.declared, static_cast<long>(faces.items.size()));
    for (const Vec3& f : faces.items) mesh.faces.push_back(tri_of(f));
    if (text.find("normal_vectors {") != std::string::npos) {
      const Block normals = read_block(text, "normal_vectors");
      EXPECT_EQ(normals.declared, static_cast<long>(normals.items.size()));
      mesh.normals = normals.items;
      const Block indices = read_block(text, "normal_indices");
      EXPECT_EQ(indices.declared, static_cast<long>(indices.items.size()));
      for (const Vec3& f : indices.items) mesh.normal_faces.push_back(tri_of(f));
    } else {
      EXPECT_EQ(text.find("normal_indices"), std::string::npos);
    }
    mesh.face_texture = faces.after;
    mesh.has_texture_list = text.find("texture_list") != std::string::npos;
    long declared_textures = 1;
    if (mesh.has_texture_list) {
      declared_textures =
          std::strtol(text.c_str() + find_after(text, "texture_list {"), nullptr, 10);
    }
    for (std::size_t c = text.find("srgb"); c != std::string::npos; c = text.find("srgb", c + 1)) {
      mesh.textures.push_back(rgb_at(text, c));
    }
    EXPECT_EQ(declared_textures, static_cast<long>(mesh.textures.size()));
    mesh.translate = vector_at(text, find_after(text, "translate"));
    meshes.push_back(mesh);
    at = next;
  }
  return meshes;
}

struct ParsedCamera {
  Vec3 location, look_at, sky;
  double aspect = 0.0, angle_deg = 0.0;
};

ParsedCamera parse_camera(const std::string& scene) {
  const std::size_t camera = find_after(scene, "camera {");
  ParsedCamera cam;
  cam.location = vector_at(scene, find_after(scene, "location", camera));
  cam.look_at = vector_at(scene, find_after(scene, "look_at", camera));
  cam.sky = vector_at(scene, find_after(scene, "sky", camera));
  cam.aspect = number_at(scene, find_after(scene, "right -x*", camera));
  cam.angle_deg = number_at(scene, find_after(scene, "angle", camera));
  return cam;
}

std::string scene_text(const std::vector<RenderMesh>& meshes, const RenderOptions& options = {}) {
  std::ostringstream out;
  write_pov_scene(out, meshes, options);
  return out.str();
}

RenderMesh one_color(const TriangleMesh& mesh, const Vec3& offset = Vec3::Zero()) {
  RenderMesh m;
  m.mesh = mesh;
  m.rgb = {180, 40, 30};
  m.offset = offset;
  return m;
}

// Every scene vertex must be the input vertex (plus offset) moved and scaled
// by one similarity; returns the scale, checking all vertices to `tolerance`
// of the scene's size. Kept faces are in input order, which pairs the vertices.
double check_similarity(const std::vector<RenderMesh>& input, const std::vector<ParsedMesh>& scene,
                        const std::vector<std::vector<std::size_t>>& kept, double tolerance) {
  std::vector<std::pair<Vec3, Vec3>> pairs;  // (input + offset, scene world)
  for (std::size_t m = 0; m < input.size(); ++m) {
    for (std::size_t f = 0; f < kept[m].size(); ++f) {
      const Tri& in = input[m].mesh.triangles[kept[m][f]];
      for (int k = 0; k < 3; ++k) {
        pairs.emplace_back(input[m].mesh.positions[in[k]] + input[m].offset,
                           scene[m].vertices[scene[m].faces[f][k]] + scene[m].translate);
      }
    }
  }
  std::size_t far = 1;
  for (std::size_t i = 1; i < pairs.size(); ++i) {
    if ((pairs[i].first - pairs[0].first).norm() > (pairs[far].first - pairs[0].first).norm())
      far = i;
  }
  const double scale =
      (pairs[far].second - pairs[0].second).norm() / (pairs[far].first - pairs[0].first).norm();
  const Vec3 shift = pairs[0].second - scale * pairs[0].first;
  double size = 0.0;
  for (const auto& p : pairs) size = std::max(size, (p.second - pairs[0].second).norm());
  for (const auto& [in, world] : pairs) {
    EXPECT_LE((world - (scale * in + shift)).norm(), tolerance * size)
        << "vertex " << in.transpose();
  }
  return scale;
}

std::vector<std::size_t> first(std::size_t n) {
  std::vector<std::size_t> indices(n);
  for (std::size_t i = 0; i < n; ++i) indices[i] = i;
  return indices;
}

std::vector<std::size_t> all_of(const TriangleMesh& mesh) { return first(mesh.triangles.size()); }

// A UV sphere tessellated the way CAD tessellators do it: the seam column
// and each pole repeated as separate vertices at the same positions (so
// shading must join them by position), long thin triangles at the poles.
TriangleMesh make_cad_sphere(const Vec3& centre, double radius, int segments, int rings) {
  TriangleMesh mesh;
  const auto index = [&](int ring, int column) {
    return static_cast<std::uint32_t>(ring * (segments + 1) + column);
  };
  for (int ring = 0; ring <= rings; ++ring) {
    const double theta = std::numbers::pi * ring / rings;
    for (int column = 0; column <= segments; ++column) {
      // The seam's last column repeats the first exactly.
      const double phi = 2.0 * std::numbers::pi * (column % segments) / segments;
      const double z = ring == 0 ? 1.0 : ring == rings ? -1.0 : std::cos(theta);
      const double r = ring == 0 || ring == rings ? 0.0 : std::sin(theta);
      mesh.positions.push_back(centre + radius * Vec3(r * std::cos(phi), r * std::sin(phi), z));
    }
  }
  for (int ring = 0; ring < rings; ++ring) {
    for (int column = 0; column < segments; ++column) {
      const std::uint32_t a = index(ring, column), b = index(ring + 1, column),
                          c = index(ring + 1, column + 1), d = index(ring, column + 1);
      // At the poles one of the pair would have no area: a is the top pole, c the bottom one.
      if (ring > 0) mesh.triangles.push_back({a, b, d});
      if (ring < rings - 1) mesh.triangles.push_back({d, b, c});
    }
  }
  return mesh;
}

Vec3 face_normal(const ParsedMesh& mesh, std::size_t f) {
  const Tri& t = mesh.faces[f];
  const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
  return (b - a).cross(c - a).normalized();
}

double degrees_between(const Vec3& u, const Vec3& v) {
  return std::atan2(u.cross(v).norm(), u.dot(v)) * 180.0 / std::numbers::pi;
}

// Every face has corner normals, each a valid index to a unit vector.
void expect_normals_well_formed(const ParsedMesh& mesh) {
  ASSERT_FALSE(mesh.normals.empty());
  ASSERT_EQ(mesh.normal_faces.size(), mesh.faces.size());
  for (const Tri& t : mesh.normal_faces) {
    for (const std::uint32_t n : t) {
      ASSERT_LT(n, mesh.normals.size());
      EXPECT_NEAR(mesh.normals[n].norm(), 1.0, 1e-7);
    }
  }
}

// ---- Tests -------------------------------------------------------------------

TEST(PovScene, CountsVerticesFacesAndTexturesAndDropsDegenerateTriangles) {
  RenderMesh cube;
  cube.mesh = test::make_box(Vec3(0.0, 0.0, 0.0), Vec3(1.0, 2.0, 3.0));
  const Rgb8 red{220, 20, 20}, blue{20, 40, 230}, green{0, 255, 0};
  for (std::size_t t = 0; t < 12; ++t) cube.face_rgb.push_back(t < 6 ? red : blue);
  // A sliver along the x edge (its middle vertex used by nothing else) and a
  // triangle repeating a corner, both green: neither they nor green may appear.
  cube.mesh.positions.push_back(Vec3(0.5, 0.0, 0.0));
  cube.mesh.triangles.push_back({0, 8, 1});
  cube.mesh.triangles.push_back({3, 5, 5});
  cube.face_rgb.push_back(green);
  cube.face_rgb.push_back(green);
  const std::string scene = scene_text({cube});

  const std::vector<ParsedMesh> meshes = parse_meshes(scene);
  ASSERT_EQ(meshes.size(), 1u);
  const ParsedMesh& m = meshes[0];
  EXPECT_EQ(m.vertices.size(), 8u);
  ASSERT_EQ(m.faces.size(), 12u);
  EXPECT_TRUE(m.has_texture_list);
  ASSERT_EQ(m.textures.size(), 2u);
  ASSERT_EQ(m.face_texture.size(), 12u);
  for (std::size_t f = 0; f < 12; ++f) {
    ASSERT_GE(m.face_texture[f], 0);
    ASSERT_LT(m.face_texture[f], 2);
    EXPECT_EQ(m.textures[m.face_texture[f]], cube.face_rgb[f]) << "face " << f;
  }
  for (const Tri& f : m.faces) {
    for (const std::uint32_t v : f) EXPECT_LT(v, m.vertices.size());
  }
  check_similarity({cube}, meshes, {first(12)}, 1e-7);
  EXPECT_NE(scene.find("camera {"), std::string::npos);
  EXPECT_EQ(scene.find("camera {"), scene.rfind("camera {"));
  EXPECT_NE(scene.find("light_source"), scene.rfind("light_source"));  // key and fill
  EXPECT_NE(scene.find("shadowless"), std::string::npos);
  EXPECT_NE(scene.find("background { color srgb <1,1,1> }"), std::string::npos);
}

TEST(PovScene, OneColorMeshHasOnePigmentAndNoTextureList) {
  RenderMesh tet = one_color(test::make_tetrahedron());
  RenderOptions options;
  options.background = {10, 20, 30};
  const std::string scene = scene_text({tet}, options);
  const std::vector<ParsedMesh> meshes = parse_meshes(scene);
  ASSERT_EQ(meshes.size(), 1u);
  EXPECT_FALSE(meshes[0].has_texture_list);
  ASSERT_EQ(meshes[0].textures.size(), 1u);
  EXPECT_EQ(meshes[0].textures[0], tet.rgb);
  EXPECT_EQ(meshes[0].faces.size(), 4u);
  for (const long t : meshes[0].face_texture) EXPECT_EQ(t, -1);
  const Rgb8 background = rgb_at(scene, find_after(scene, "background {"));
  EXPECT_EQ(background, options.background);
  // Coordinates with no short decimal form survive to float precision and better.
  check_similarity({tet}, meshes, {all_of(tet.mesh)}, 1e-7);
}

TEST(PovScene, OffsetsMoveMeshesApart) {
  const TriangleMesh box = test::make_box(Vec3(-1.0, 0.5, 2.0), Vec3(1.0, 1.0, 1.0));
  const Vec3 offset(5.0, -2.0, 0.25);
  const std::vector<RenderMesh> input = {one_color(box), one_color(box, offset)};
  const std::vector<ParsedMesh> meshes = parse_meshes(scene_text(input));
  ASSERT_EQ(meshes.size(), 2u);
  // Same mesh, same vertices; only the translate differs, by the scaled offset.
  ASSERT_EQ(meshes[0].vertices.size(), meshes[1].vertices.size());
  for (std::size_t v = 0; v < meshes[0].vertices.size(); ++v) {
    EXPECT_LE((meshes[0].vertices[v] - meshes[1].vertices[v]).norm(), 1e-12);
  }
  const double scale = check_similarity(input, meshes, {all_of(box), all_of(box)}, 1e-7);
  EXPECT_LE(((meshes[1].translate - meshes[0].translate) - scale * offset).norm(),
            1e-7 * scale * offset.norm());
}

// Projects every scene vertex through the parsed camera (POV-Ray's perspective
// camera: `angle` is the horizontal field of view, `right`/`up` give the
// aspect ratio) and checks that the meshes are inside the picture and fill it.
void expect_framed(const std::string& scene, const RenderOptions& options) {
  const ParsedCamera cam = parse_camera(scene);
  EXPECT_NEAR(cam.aspect, static_cast<double>(options.width) / options.height, 1e-6);
  const Vec3 forward = (cam.look_at - cam.location).normalized();
  EXPECT_GT(forward.dot(-options.view_direction.normalized()), 1.0 - 1e-6)
      << "camera looks from the view direction";
  const Vec3 right = forward.cross(cam.sky).normalized();
  const Vec3 up = right.cross(forward);
  EXPECT_GT(up.dot(options.up), 0.0) << "picture's up is the options' up";
  const double tan_x = std::tan(0.5 * cam.angle_deg * std::numbers::pi / 180.0);
  const double tan_y = tan_x / cam.aspect;
  double widest = 0.0;
  for (const ParsedMesh& mesh : parse_meshes(scene)) {
    for (const Vec3& v : mesh.vertices) {
      const Vec3 q = v + mesh.translate - cam.location;
      const double depth = q.dot(forward);
      ASSERT_GT(depth, 0.0);
      const double x = q.dot(right) / depth / tan_x, y = q.dot(up) / depth / tan_y;
      EXPECT_LE(std::abs(x), 0.99) << "x " << x;
      EXPECT_LE(std::abs(y), 0.99) << "y " << y;
      widest = std::max({widest, std::abs(x), std::abs(y)});
    }
  }
  EXPECT_GE(widest, 0.8) << "meshes fill the picture";
}

TEST(PovScene, CameraFramesTinyAndHugeMeshes) {
  struct Case {
    Vec3 origin, size;
    int width, height;
  };
  const Case cases[] = {{Vec3(1e4, -2e4, 5e3), Vec3(1e-3, 2e-3, 5e-4), 1200, 800},
                        {Vec3(-3.0, 0.0, 1.0), Vec3(1.0, 1.0, 1.0), 300, 900},
                        {Vec3(0.0, 0.0, 0.0), Vec3(1e4, 3e3, 8e3), 8192, 16},
                        {Vec3(2e-3, 0.0, 0.0), Vec3(1e-3, 1e-3, 1e-3), 16, 16}};
  for (const Case& c : cases) {
    SCOPED_TRACE("size " + std::to_string(c.size.x()) + ", " + std::to_string(c.width) + "x" +
                 std::to_string(c.height));
    RenderOptions options;
    options.width = c.width;
    options.height = c.height;
    const std::vector<RenderMesh> input = {one_color(test::make_box(c.origin, c.size)),
                                           one_color(test::make_tetrahedron(), c.origin + c.size)};
    // Scale the tetrahedron to the box's size so both matter for the framing.
    std::vector<RenderMesh> scaled = input;
    for (Vec3& p : scaled[1].mesh.positions) p *= c.size.norm();
    const std::string scene = scene_text(scaled, options);
    expect_framed(scene, options);
    check_similarity(scaled, parse_meshes(scene), {all_of(scaled[0].mesh), all_of(scaled[1].mesh)},
                     1e-6);
  }
}

TEST(PovScene, CameraFollowsViewDirectionAndUp) {
  RenderOptions options;
  options.view_direction = Vec3(0.3, 2.0, -0.4);
  options.up = Vec3(0.0, 1.0, 1.0);  // not perpendicular to the view direction
  const std::vector<RenderMesh> input = {
      one_color(test::make_box(Vec3::Zero(), Vec3(4.0, 1.0, 0.5)))};
  expect_framed(scene_text(input, options), options);
}

TEST(PovScene, NoTriangleWithAreaIsRefused) {
  RenderMesh flat;
  flat.mesh.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)};
  flat.mesh.triangles = {{0, 1, 2}, {0, 0, 1}};
  EXPECT_THROW(scene_text({flat}), InvalidInputError);
  RenderMesh out_of_range = flat;
  out_of_range.mesh.triangles = {{0, 1, 7}};
  const std::string message = test::message_of([&] { scene_text({out_of_range}); });
  EXPECT_NE(message.find("meshes[0].mesh.triangles[0]"), std::string::npos) << message;
}

TEST(PovScene, CubeCornersKeepTheirFaceNormals) {
  // All edges are 90 degrees, sharper than the default crease angle.
  const RenderMesh cube = one_color(test::make_box(Vec3(1.0, -2.0, 0.5), Vec3(1.0, 2.0, 3.0)));
  const std::vector<ParsedMesh> meshes = parse_meshes(scene_text({cube}));
  ASSERT_EQ(meshes.size(), 1u);
  const ParsedMesh& m = meshes[0];
  expect_normals_well_formed(m);
  EXPECT_EQ(m.normal_faces.size(), 12u);
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_LE((m.normals[m.normal_faces[f][k]] - face_normal(m, f)).norm(), 1e-7)
          << "face " << f << " corner " << k;
    }
  }
  EXPECT_EQ(m.normals.size(), 6u) << "one normal per side, written once";
}

TEST(PovScene, FineSphereNormalsAreRadial) {
  const Vec3 centre(10.0, -4.0, 2.5);
  const RenderMesh sphere = one_color(make_cad_sphere(centre, 3.0, 48, 24));
  const std::vector<ParsedMesh> meshes = parse_meshes(scene_text({sphere}));
  ASSERT_EQ(meshes.size(), 1u);
  const ParsedMesh& m = meshes[0];
  expect_normals_well_formed(m);
  // The sphere is symmetric, so its box centre (the scene's origin of this
  // mesh) is its centre; the radial direction is the vertex itself.
  Vec3 lo = m.vertices[0], hi = m.vertices[0];
  for (const Vec3& v : m.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Vec3 middle = 0.5 * (lo + hi);
  double worst_smooth = 0.0, worst_flat = 0.0;
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const Vec3 radial = (m.vertices[m.faces[f][k]] - middle).normalized();
      worst_smooth =
          std::max(worst_smooth, degrees_between(m.normals[m.normal_faces[f][k]], radial));
      worst_flat = std::max(worst_flat, degrees_between(face_normal(m, f), radial));
    }
  }
  EXPECT_LT(worst_smooth, 1.0);
  EXPECT_GT(worst_flat, 3.0) << "flat normals would fail the bound above";
  // Repeated seam and pole vertices share their position's one normal.
  std::size_t positions = 0;
  for (std::size_t v = 0; v < m.vertices.size(); ++v) {
    bool repeated = false;
    for (std::size_t w = 0; w < v && !repeated; ++w) repeated = m.vertices[w] == m.vertices[v];
    if (!repeated) ++positions;
  }
  EXPECT_EQ(positions, 48u * 23u + 2u);
  EXPECT_EQ(m.normals.size(), positions);
}

// The largest angle between the normals of faces sharing an edge, and between
// any two faces sharing a position, over the whole parsed mesh.
struct NormalSpread {
  double across_edges = 0.0, around_vertices = 0.0;
};
NormalSpread normal_spread(const ParsedMesh& m) {
  NormalSpread spread;
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::size_t>> faces_of_edge;
  std::vector<std::vector<std::size_t>> faces_of_vertex(m.vertices.size());
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = m.faces[f][k], b = m.faces[f][(k + 1) % 3];
      faces_of_edge[{std::min(a, b), std::max(a, b)}].push_back(f);
      faces_of_vertex[a].push_back(f);
    }
  }
  for (const auto& [edge, faces] : faces_of_edge) {
    for (const std::size_t g : faces) {
      spread.across_edges = std::max(spread.across_edges,
                                     degrees_between(face_normal(m, faces[0]), face_normal(m, g)));
    }
  }
  for (const auto& faces : faces_of_vertex) {
    for (const std::size_t f : faces) {
      for (const std::size_t g : faces) {
        spread.around_vertices =
            std::max(spread.around_vertices, degrees_between(face_normal(m, f), face_normal(m, g)));
      }
    }
  }
  return spread;
}

// A coarse round part: every edge is flatter than the crease angle, yet the
// faces around a vertex differ by more. It must shade smooth all over, one
// normal per vertex, not break into facets where far faces of a fan differ.
TEST(PovScene, CoarseRoundPartShadesSmoothWhereEveryEdgeIsSmooth) {
  RenderMesh ball = one_color(make_cad_sphere(Vec3::Zero(), 1.0, 12, 6));
  // The sphere's seam and poles repeat vertices; weld them here so the
  // spread below sees every face around a position.
  TriangleMesh& mesh = ball.mesh;
  std::map<std::array<double, 3>, std::uint32_t> welded;
  std::vector<Vec3> positions;
  for (Tri& t : mesh.triangles) {
    for (std::uint32_t& v : t) {
      const Vec3& p = mesh.positions[v];
      const auto [it, added] = welded.emplace(std::array<double, 3>{p.x(), p.y(), p.z()},
                                              static_cast<std::uint32_t>(positions.size()));
      if (added) positions.push_back(p);
      v = it->second;
    }
  }
  mesh.positions = positions;
  const ParsedMesh m = parse_meshes(scene_text({ball})).at(0);
  expect_normals_well_formed(m);
  const NormalSpread spread = normal_spread(m);
  ASSERT_LT(spread.across_edges, 35.0);
  ASSERT_GT(spread.around_vertices, 35.0);
  EXPECT_EQ(m.normals.size(), m.vertices.size());
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const Vec3 radial = m.vertices[m.faces[f][k]].normalized();
      EXPECT_LT(degrees_between(m.normals[m.normal_faces[f][k]], radial), 5.0);
    }
  }
}

// Two triangles folded along their shared edge by 20 degrees.
TriangleMesh folded_pair() {
  const double fold = 20.0 * std::numbers::pi / 180.0;
  TriangleMesh mesh;
  mesh.positions = {Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3(-1, 0.5, 0),
                    Vec3(std::cos(fold), 0.5, std::sin(fold))};
  mesh.triangles = {{0, 1, 2}, {1, 0, 3}};
  return mesh;
}

TEST(PovScene, CreaseAngleDecidesWhichEdgesShadeSmooth) {
  const RenderMesh pair = one_color(folded_pair());
  const auto shared_edge_spread = [&](double crease_angle_deg) {
    RenderOptions options;
    options.crease_angle_deg = crease_angle_deg;
    const ParsedMesh m = parse_meshes(scene_text({pair}, options)).at(0);
    expect_normals_well_formed(m);
    // Corners 0, 1 of face 0 and 1, 0 of face 1 sit on the shared edge.
    return degrees_between(m.normals[m.normal_faces[0][0]], m.normals[m.normal_faces[1][1]]);
  };
  EXPECT_NEAR(shared_edge_spread(15.0), 20.0, 1e-4) << "sharp: each face its own normal";
  EXPECT_NEAR(shared_edge_spread(35.0), 0.0, 1e-4) << "smooth: one normal on the edge";
}

TEST(PovScene, ZeroCreaseAngleShadesFlat) {
  RenderOptions options;
  options.crease_angle_deg = 0.0;
  const RenderMesh sphere = one_color(make_cad_sphere(Vec3::Zero(), 1.0, 16, 8));
  const std::string scene = scene_text({sphere}, options);
  EXPECT_EQ(scene.find("normal_vectors"), std::string::npos);
  EXPECT_EQ(scene.find("normal_indices"), std::string::npos);
  const std::vector<ParsedMesh> meshes = parse_meshes(scene);
  ASSERT_EQ(meshes.size(), 1u);
  EXPECT_EQ(meshes[0].faces.size(), sphere.mesh.triangles.size());
  EXPECT_TRUE(meshes[0].normals.empty());
  // The same mesh with the default angle does get them.
  EXPECT_NE(scene_text({sphere}).find("normal_vectors"), std::string::npos);
}

// The light_source lines of `text` and whether each casts shadows.
std::vector<bool> lights_casting_shadows(const std::string& text) {
  std::vector<bool> shadows;
  for (std::size_t at = text.find("light_source {"); at != std::string::npos;
       at = text.find("light_source {", at + 1)) {
    const std::string line = text.substr(at, text.find('\n', at) - at);
    shadows.push_back(line.find("shadowless") == std::string::npos);
  }
  return shadows;
}

TEST(PovScene, SmoothPartsCastNoShadowOnThemselvesButOnTheFloor) {
  const std::vector<RenderMesh> input = {one_color(test::make_box(Vec3::Zero(), Vec3::Ones()))};
  // Smooth: the parts' lights are shadowless; the one shadowing key light is
  // in a light_group with the floor, lighting nothing else.
  const std::string smooth = scene_text(input);
  const std::size_t group = smooth.find("light_group {");
  ASSERT_NE(group, std::string::npos);
  const std::size_t group_end = smooth.find("global_lights off\n}", group);
  ASSERT_NE(group_end, std::string::npos);
  const std::string outside = smooth.substr(0, group),
                    inside = smooth.substr(group, group_end - group);
  EXPECT_EQ(lights_casting_shadows(outside), (std::vector<bool>{false, false}));
  EXPECT_EQ(lights_casting_shadows(inside), (std::vector<bool>{true, false}));
  EXPECT_NE(inside.find("plane {"), std::string::npos);
  EXPECT_EQ(outside.find("plane {"), std::string::npos);
  EXPECT_GT(smooth.find("mesh2 {"), group_end) << "the part is outside the group";
  // Flat: as before, the key light shadows everything, no group.
  RenderOptions flat;
  flat.crease_angle_deg = 0.0;
  const std::string faceted = scene_text(input, flat);
  EXPECT_EQ(faceted.find("light_group"), std::string::npos);
  EXPECT_EQ(lights_casting_shadows(faceted), (std::vector<bool>{true, false}));
  EXPECT_NE(faceted.find("plane {"), std::string::npos);
}

}  // namespace
}  // namespace shotpaint
