#include "shotpaint/export/render/pov_scene.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

// POV-Ray's intersection tolerances are absolute and it keeps mesh vertices
// as float, so parts of 1e-3 or 1e4 units would shade badly as they are. The
// scene is therefore written in "scene units": the whole picture is moved to
// the origin and scaled to this diagonal, which POV-Ray handles best.
constexpr double kSceneDiagonal = 10.0;
// Room left around the parts, as a factor on the tightest framing.
constexpr double kMargin = 1.08;
// Half the field of view along the picture's shorter side, and the most we
// allow along the longer side (very wide pictures would otherwise distort).
const double kTanShortHalfAngle = std::tan(12.5 * std::numbers::pi / 180.0);
const double kTanLongHalfAngleMax = std::tan(60.0 * std::numbers::pi / 180.0);
// Lights, as fractions of full white.
constexpr double kKeyIntensity = 1.0;
constexpr double kFillIntensity = 0.45;
// How much darker the floor is where the key light is blocked.
constexpr double kShadowDepth = 0.3;

// 9 significant digits: more than float (POV-Ray's mesh storage) can hold,
// and independent of the part's size.
std::string num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", v == 0.0 ? 0.0 : v);  // no "-0"
  return buffer;
}

std::string vec(const Vec3& v) {
  return "<" + num(v.x()) + "," + num(v.y()) + "," + num(v.z()) + ">";
}

// The picture's bytes are sRGB; POV-Ray 3.7 with assumed_gamma 1 works in
// linear light, and `srgb` converts on input so the colours come out as given.
std::string srgb(const Rgb8& rgb) { return "srgb " + vec(Vec3(rgb[0], rgb[1], rgb[2]) / 255.0); }

// Zero area in POV-Ray's own test (float vertices, exact zero), or so thin
// compared to its longest edge that it could not show as more than a line.
bool degenerate(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 e1 = b - a, e2 = c - a, e3 = c - b;
  const double longest = std::max({e1.squaredNorm(), e2.squaredNorm(), e3.squaredNorm()});
  return !(e1.cross(e2).norm() > 1e-9 * longest);
}

bool degenerate_as_float(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 fa = a.cast<float>().cast<double>(), fb = b.cast<float>().cast<double>(),
             fc = c.cast<float>().cast<double>();
  return (fb - fa).cross(fc - fa).squaredNorm() == 0.0;
}

// One mesh as it goes into the scene: vertices used by kept faces, relative to
// the mesh's own centre (best float precision), in scene units.
struct SceneMesh {
  std::vector<Vec3> vertices;
  std::vector<Tri> faces;
  std::vector<std::uint32_t> face_texture;  // empty: one colour
  std::vector<Rgb8> textures;
  Vec3 translate = Vec3::Zero();
  // Smooth shading: each face's corner normals, indices into `normals`
  // (both empty: flat shading).
  std::vector<Vec3> normals;
  std::vector<Tri> face_normals;
};

std::vector<std::vector<Tri>> kept_triangles(const std::vector<RenderMesh>& meshes) {
  std::vector<std::vector<Tri>> kept(meshes.size());
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const TriangleMesh& mesh = meshes[m].mesh;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      const Tri& tri = mesh.triangles[t];
      for (const std::uint32_t v : tri) {
        if (v >= mesh.positions.size()) {
          throw InvalidInputError("meshes[" + std::to_string(m) + "].mesh.triangles[" +
                                  std::to_string(t) + "]: vertex index " + std::to_string(v) +
                                  " out of range");
        }
      }
      if (!degenerate(mesh.positions[tri[0]], mesh.positions[tri[1]], mesh.positions[tri[2]])) {
        kept[m].push_back(tri);
      }
    }
  }
  return kept;
}

std::vector<SceneMesh> scene_meshes(const std::vector<RenderMesh>& meshes) {
  const std::vector<std::vector<Tri>> kept = kept_triangles(meshes);
  Box3 all;
  std::vector<Box3> own(meshes.size());
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    for (const Tri& tri : kept[m]) {
      for (const std::uint32_t v : tri) {
        own[m].extend(meshes[m].mesh.positions[v]);
        all.extend(meshes[m].mesh.positions[v] + meshes[m].offset);
      }
    }
  }
  if (!(all.diagonal() > 0.0))
    throw InvalidInputError("meshes: no triangle with an area to render");
  const Vec3 centre = 0.5 * (all.min + all.max);
  const double scale = kSceneDiagonal / all.diagonal();

  std::vector<SceneMesh> out;
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    if (kept[m].empty()) continue;
    const RenderMesh& in = meshes[m];
    const Vec3 own_centre = 0.5 * (own[m].min + own[m].max);
    SceneMesh scene;
    scene.translate = (own_centre + in.offset - centre) * scale;
    std::vector<std::uint32_t> new_index(in.mesh.positions.size(), UINT32_MAX);
    std::map<Rgb8, std::uint32_t> texture_of;
    for (std::size_t t = 0; t < in.mesh.triangles.size(); ++t) {
      const Tri& tri = in.mesh.triangles[t];
      const Vec3 a = (in.mesh.positions[tri[0]] - own_centre) * scale;
      const Vec3 b = (in.mesh.positions[tri[1]] - own_centre) * scale;
      const Vec3 c = (in.mesh.positions[tri[2]] - own_centre) * scale;
      if (degenerate(a, b, c) || degenerate_as_float(a, b, c)) continue;
      Tri face;
      for (int k = 0; k < 3; ++k) {
        std::uint32_t& index = new_index[tri[k]];
        if (index == UINT32_MAX) {
          index = static_cast<std::uint32_t>(scene.vertices.size());
          scene.vertices.push_back((in.mesh.positions[tri[k]] - own_centre) * scale);
        }
        face[k] = index;
      }
      scene.faces.push_back(face);
      if (!in.face_rgb.empty()) {
        const auto [it, added] =
            texture_of.emplace(in.face_rgb[t], static_cast<std::uint32_t>(scene.textures.size()));
        if (added) scene.textures.push_back(in.face_rgb[t]);
        scene.face_texture.push_back(it->second);
      }
    }
    if (scene.faces.empty()) continue;
    if (in.face_rgb.empty()) scene.textures.push_back(in.rgb);
    out.push_back(std::move(scene));
  }
  if (out.empty()) throw InvalidInputError("meshes: no triangle with an area to render");
  return out;
}

// The unit normal of each face and its angle at each corner.
struct FaceShape {
  std::vector<Vec3> normal;
  std::vector<std::array<double, 3>> corner_angle;
};

FaceShape face_shapes(const SceneMesh& mesh) {
  FaceShape shape;
  for (const Tri& face : mesh.faces) {
    const std::array<Vec3, 3> p = {mesh.vertices[face[0]], mesh.vertices[face[1]],
                                   mesh.vertices[face[2]]};
    shape.normal.push_back((p[1] - p[0]).cross(p[2] - p[0]).normalized());
    std::array<double, 3> angle{};
    for (int k = 0; k < 3; ++k) {
      const Vec3 e1 = p[(k + 1) % 3] - p[k], e2 = p[(k + 2) % 3] - p[k];
      angle[k] = std::atan2(e1.cross(e2).norm(), e1.dot(e2));  // accurate for slivers too
    }
    shape.corner_angle.push_back(angle);
  }
  return shape;
}

// The corners (3 * face + k) meeting at each position, as ranges into one
// list. Corners are grouped by position rather than by vertex: CAD
// tessellations mesh each B-rep face on its own and repeat the vertices along
// shared edges, which would otherwise shade as seams across smooth joins.
struct CornersAround {
  std::vector<std::uint32_t> group;  // per vertex
  std::vector<std::uint32_t> start;  // per group, and one past the last
  std::vector<std::uint32_t> corners;
};

CornersAround corners_around(const SceneMesh& mesh) {
  CornersAround around;
  std::map<std::array<double, 3>, std::uint32_t> group_of;
  for (const Vec3& v : mesh.vertices) {
    const auto [it, added] = group_of.emplace(std::array<double, 3>{v.x(), v.y(), v.z()},
                                              static_cast<std::uint32_t>(group_of.size()));
    around.group.push_back(it->second);
  }
  around.start.assign(group_of.size() + 1, 0);
  for (const Tri& face : mesh.faces) {
    for (const std::uint32_t v : face) ++around.start[around.group[v] + 1];
  }
  for (std::size_t g = 1; g < around.start.size(); ++g) around.start[g] += around.start[g - 1];
  std::vector<std::uint32_t> next(around.start.begin(), around.start.end() - 1);
  around.corners.resize(3 * mesh.faces.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      around.corners[next[around.group[mesh.faces[f][k]]]++] =
          static_cast<std::uint32_t>(3 * f + k);
    }
  }
  return around;
}

// The root of `i` in a union-find forest, halving paths on the way.
std::uint32_t find_root(std::vector<std::uint32_t>& parent, std::uint32_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// Smooth shading that keeps sharp edges. The faces around a position split
// into sectors at its sharp edges (faces meeting at more than the crease
// angle); every corner takes the average normal of its sector. Sectors,
// rather than "the faces within the crease angle of this one", because a
// coarse tessellation of a round part has fans whose far faces differ by more
// than the angle while every edge is smooth: picking faces per corner gives
// neighbouring corners different averages, and each triangle shows as a facet.
// Weights are the faces' angles at the corner: area weights would let one long
// thin CAD triangle outweigh its neighbours, and both area and count weights
// depend on how finely a face happens to be split. Identical normals (as
// POV-Ray's floats) are written once: a sector costs one normal.
void add_corner_normals(SceneMesh& mesh, double crease_angle_deg) {
  const FaceShape shape = face_shapes(mesh);
  const CornersAround around = corners_around(mesh);
  const double min_cos = std::cos(crease_angle_deg * std::numbers::pi / 180.0);
  const auto other_groups = [&](std::uint32_t corner) {
    const Tri& face = mesh.faces[corner / 3];
    const std::uint32_t k = corner % 3;
    return std::array<std::uint32_t, 2>{around.group[face[(k + 1) % 3]],
                                        around.group[face[(k + 2) % 3]]};
  };
  std::map<std::array<float, 3>, std::uint32_t> index_of;
  mesh.face_normals.resize(mesh.faces.size());
  std::vector<std::uint32_t> parent;
  std::vector<Vec3> sum;
  for (std::size_t g = 0; g + 1 < around.start.size(); ++g) {
    const std::uint32_t* corners = around.corners.data() + around.start[g];
    const std::uint32_t count = around.start[g + 1] - around.start[g];
    parent.resize(count);
    for (std::uint32_t i = 0; i < count; ++i) parent[i] = i;
    for (std::uint32_t i = 0; i < count; ++i) {
      const auto edges_i = other_groups(corners[i]);
      const Vec3& normal_i = shape.normal[corners[i] / 3];
      for (std::uint32_t j = i + 1; j < count; ++j) {
        const auto edges_j = other_groups(corners[j]);
        const bool share_edge = edges_i[0] == edges_j[0] || edges_i[0] == edges_j[1] ||
                                edges_i[1] == edges_j[0] || edges_i[1] == edges_j[1];
        if (share_edge && normal_i.dot(shape.normal[corners[j] / 3]) >= min_cos) {
          parent[find_root(parent, i)] = find_root(parent, j);
        }
      }
    }
    sum.assign(count, Vec3::Zero());
    for (std::uint32_t i = 0; i < count; ++i) {
      sum[find_root(parent, i)] +=
          shape.corner_angle[corners[i] / 3][corners[i] % 3] * shape.normal[corners[i] / 3];
    }
    for (std::uint32_t i = 0; i < count; ++i) {
      const Vec3& own = shape.normal[corners[i] / 3];
      const Vec3& total = sum[find_root(parent, i)];
      // A sector can wrap round far enough for its average to face away from
      // one of its faces; that face would shade inside out, so it keeps its own.
      const Vec3 normal = total.dot(own) > 0.0 ? Vec3(total.normalized()) : own;
      const std::array<float, 3> key = {static_cast<float>(normal.x()),
                                        static_cast<float>(normal.y()),
                                        static_cast<float>(normal.z())};
      const auto [it, added] =
          index_of.emplace(key, static_cast<std::uint32_t>(mesh.normals.size()));
      if (added) mesh.normals.push_back(normal);
      mesh.face_normals[corners[i] / 3][corners[i] % 3] = it->second;
    }
  }
}

// A camera basis in our right-handed world: `forward` towards the scene,
// `right` and `up` as seen on the picture.
struct CameraFrame {
  Vec3 forward, right, up;
  double tan_x = 0.0, tan_y = 0.0;  // half field of view, horizontal and vertical
  Vec3 target = Vec3::Zero();
  double distance = 0.0;
  Vec3 location() const { return target - forward * distance; }
};

// The nearest distance from `target` at which every point lies inside the
// view (with the margin) and in front of the camera.
double framing_distance(const CameraFrame& cam, const std::vector<Vec3>& points) {
  double distance = 0.0;
  for (const Vec3& p : points) {
    const Vec3 q = p - cam.target;
    const double ahead = q.dot(cam.forward);
    distance = std::max({distance, kMargin * std::abs(q.dot(cam.right)) / cam.tan_x - ahead,
                         kMargin * std::abs(q.dot(cam.up)) / cam.tan_y - ahead,
                         0.05 * kSceneDiagonal - ahead});
  }
  return distance;
}

CameraFrame frame_camera(const std::vector<Vec3>& points, const RenderOptions& options) {
  CameraFrame cam;
  cam.forward = -options.view_direction.normalized();
  cam.right = cam.forward.cross(options.up.normalized()).normalized();
  cam.up = cam.right.cross(cam.forward);
  const double aspect = static_cast<double>(options.width) / options.height;
  cam.tan_x = aspect >= 1.0 ? kTanShortHalfAngle * aspect : kTanShortHalfAngle;
  cam.tan_x =
      std::min(cam.tan_x, aspect >= 1.0 ? kTanLongHalfAngleMax : kTanLongHalfAngleMax * aspect);
  cam.tan_y = cam.tan_x / aspect;
  // The box centre does not always project to the centre of the silhouette;
  // a few passes of re-aiming at the silhouette's centre fill the frame better.
  for (int pass = 0;; ++pass) {
    cam.distance = framing_distance(cam, points);
    if (pass == 3) break;
    double lo_x = INFINITY, hi_x = -INFINITY, lo_y = INFINITY, hi_y = -INFINITY;
    for (const Vec3& p : points) {
      const Vec3 q = p - cam.target;
      const double depth = cam.distance + q.dot(cam.forward);
      lo_x = std::min(lo_x, q.dot(cam.right) / depth);
      hi_x = std::max(hi_x, q.dot(cam.right) / depth);
      lo_y = std::min(lo_y, q.dot(cam.up) / depth);
      hi_y = std::max(hi_y, q.dot(cam.up) / depth);
    }
    cam.target += cam.distance * (0.5 * (lo_x + hi_x) * cam.right + 0.5 * (lo_y + hi_y) * cam.up);
  }
  return cam;
}

void write_camera(std::ostream& out, const CameraFrame& cam, const RenderOptions& options) {
  const double aspect = static_cast<double>(options.width) / options.height;
  // POV-Ray is left-handed; a negative `right` makes look_at build a
  // right-handed camera, so our right-handed world is not mirrored.
  out << "camera {\n  perspective\n  location " << vec(cam.location()) << "\n  sky " << vec(cam.up)
      << "\n  up y\n  right -x*" << num(aspect) << "\n  angle "
      << num(2.0 * std::atan(cam.tan_x) * 180.0 / std::numbers::pi) << "\n  look_at "
      << vec(cam.target) << "\n}\n";
}

// A key light from above-left of the camera casting the floor shadow, and a
// weaker shadowless fill from the right so that no side goes black. Parallel
// lights keep the floor's lighting even, which the shadow catcher relies on.
// With smooth shading the parts must not shadow themselves: a coarse
// tessellation blocks the key light where its corner normals say lit (the
// "shadow terminator"), which draws jagged dark facets along the shadow's
// edge. Then the parts see a shadowless key, and the shadow-casting one
// lights only the floor (a light_group; objects outside it still cast
// shadows into it), so the floor shadow stays.
void write_lights_and_floor(std::ostream& out, const CameraFrame& cam,
                            const std::vector<Vec3>& points, const RenderOptions& options) {
  const Vec3 back = -cam.forward;
  const Vec3 key = (-0.35 * cam.right + 0.5 * cam.up + 0.8 * back).normalized();
  const Vec3 fill = (0.8 * cam.right + 0.15 * cam.up + 0.6 * back).normalized();
  const double far = 4.0 * (cam.distance + kSceneDiagonal);
  const auto light = [&](const Vec3& direction, double intensity, bool shadows) {
    return "light_source { " + vec(cam.target + far * direction) + " color rgb " + num(intensity) +
           " parallel point_at " + vec(cam.target) + (shadows ? " }\n" : " shadowless }\n");
  };
  const bool self_shadows = !(options.crease_angle_deg > 0.0);
  out << light(key, kKeyIntensity, self_shadows) << light(fill, kFillIntensity, false);

  // The floor is a shadow catcher: where lit it has exactly the background's
  // colour (so it cannot be seen), under the parts it is darker. Only when the
  // camera and the key light are above it; seen from below it would hide the parts.
  const Vec3 up = options.up.normalized();
  double lowest = INFINITY;
  for (const Vec3& p : points) lowest = std::min(lowest, p.dot(up));
  const double height = lowest - 1e-3 * kSceneDiagonal;
  const double key_cos = key.dot(up);
  const double fill_cos = std::max(0.0, fill.dot(up));
  if (key_cos < 0.3 || cam.location().dot(up) <= height + 1e-3 * kSceneDiagonal) return;
  const double diffuse = kShadowDepth / (kKeyIntensity * key_cos);
  const double emission = 1.0 - diffuse * (kKeyIntensity * key_cos + kFillIntensity * fill_cos);
  if (emission < 0.0) return;
  const std::string floor = "plane { " + vec(up) + ", " + num(height) + "\n  pigment { " +
                            srgb(options.background) + " }\n  finish { ambient 0 emission " +
                            num(emission) + " diffuse " + num(diffuse) + " }\n}\n";
  if (self_shadows) {
    out << floor;
  } else {
    out << "light_group {\n"
        << light(key, kKeyIntensity, true) << light(fill, kFillIntensity, false) << floor
        << "global_lights off\n}\n";
  }
}

void write_mesh(std::ostream& out, const SceneMesh& mesh) {
  out << "mesh2 {\n  vertex_vectors { " << mesh.vertices.size();
  for (const Vec3& v : mesh.vertices) out << ",\n    " << vec(v);
  out << "\n  }\n";
  const bool smooth = !mesh.face_normals.empty();
  if (smooth) {
    out << "  normal_vectors { " << mesh.normals.size();
    for (const Vec3& n : mesh.normals) out << ",\n    " << vec(n);
    out << "\n  }\n";
  }
  const bool per_face = !mesh.face_texture.empty();
  if (per_face) {
    out << "  texture_list { " << mesh.textures.size();
    for (const Rgb8& rgb : mesh.textures) {
      out << ",\n    texture { pigment { " << srgb(rgb) << " } finish { Shotpaint_Plastic } }";
    }
    out << "\n  }\n";
  }
  out << "  face_indices { " << mesh.faces.size();
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Tri& t = mesh.faces[f];
    out << ",\n    <" << t[0] << "," << t[1] << "," << t[2] << ">";
    if (per_face) out << "," << mesh.face_texture[f];
  }
  out << "\n  }\n";
  if (smooth) {
    out << "  normal_indices { " << mesh.face_normals.size();
    for (const Tri& t : mesh.face_normals)
      out << ",\n    <" << t[0] << "," << t[1] << "," << t[2] << ">";
    out << "\n  }\n";
  }
  if (!per_face) {
    out << "  texture { pigment { " << srgb(mesh.textures.front())
        << " } finish { Shotpaint_Plastic } }\n";
  }
  out << "  translate " << vec(mesh.translate) << "\n}\n";
}

}  // namespace

void write_pov_scene(std::ostream& out, const std::vector<RenderMesh>& meshes,
                     const RenderOptions& options) {
  std::vector<SceneMesh> scene = scene_meshes(meshes);
  if (options.crease_angle_deg > 0.0) {
    for (SceneMesh& mesh : scene) add_corner_normals(mesh, options.crease_angle_deg);
  }
  std::vector<Vec3> points;
  std::size_t face_count = 0;
  for (const SceneMesh& mesh : scene) {
    for (const Vec3& v : mesh.vertices) points.push_back(v + mesh.translate);
    face_count += mesh.faces.size();
  }
  const CameraFrame cam = frame_camera(points, options);

  out << "// Shotpaint picture: " << scene.size() << " meshes, " << face_count
      << " triangles, in scene units (moved to the origin, scaled to a diagonal of "
      << num(kSceneDiagonal) << ").\n";
  out << "#version 3.7;\n";
  out << "global_settings { assumed_gamma 1.0 ambient_light rgb 1 max_trace_level 5 }\n";
  out << "background { color " << srgb(options.background) << " }\n";
  write_camera(out, cam, options);
  write_lights_and_floor(out, cam, points, options);
  out << "#declare Shotpaint_Plastic = finish { ambient 0.1 diffuse 0.75 phong 0.35 phong_size 45 "
         "}\n";
  for (const SceneMesh& mesh : scene) write_mesh(out, mesh);
}

}  // namespace shotpaint
