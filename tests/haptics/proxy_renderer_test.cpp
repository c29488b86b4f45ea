#include "shotpaint/haptics/proxy_renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <new>
#include <string>
#include <vector>

#include "geometry/paint_test_meshes.h"
#include "geometry/test_meshes.h"
#include "haptics/lcg.h"
#include "haptics/proxy_test_support.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/paint/triangle_bvh.h"
#include "shotpaint/geometry/primitive_distance.h"

// Allocation counting for the tick-safety test: every global operator new in
// this test binary goes through here; the count is per thread so other
// threads (the loop tests' workers) cannot disturb it.
namespace {
thread_local std::size_t t_allocations = 0;
}  // namespace

void* operator new(std::size_t size) {
  ++t_allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t size, std::align_val_t align) {
  ++t_allocations;
  const std::size_t a = static_cast<std::size_t>(align);
  if (void* p = std::aligned_alloc(a, (size + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
// Not inlined, so the compiler does not pair free() with new at call sites.
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}

namespace shotpaint::haptics {
namespace {

using namespace proxy_test;

TEST(ProxyRenderer, PlaneWallPushesBackByStiffnessTimesDepth) {
  const TriangleMesh grid = test::flat_grid(8, 2.0);
  for (double radius : {0.0, 0.1}) {
    for (bool shading : {false, true}) {
      for (double depth : {0.001, 0.01, 0.05, 0.3}) {
        ProxyRenderer r(grid, frictionless(radius, shading));
        const Vec3 device(1.03, 0.97, radius - depth);
        const ProxyResult res = press(r, Vec3(1.03, 0.97, 0.5), device);
        ASSERT_TRUE(res.contact);
        // Exact up to the proxy's skin (1e-9 of the model's size, ~5e-9 here).
        const double skin = 1e-8;
        EXPECT_LT((res.force - Vec3(0, 0, kK * depth)).norm(), kK * skin)
            << "radius " << radius << " depth " << depth;
        EXPECT_NEAR(res.depth, depth, skin);
        EXPECT_NEAR(res.normal_force, kK * depth, kK * skin);
        EXPECT_LT((res.normal - Vec3::UnitZ()).norm(), 1e-9);
        EXPECT_NEAR(res.proxy.z(), radius, 1e-8);
        EXPECT_GE(res.proxy.z(), radius);
        EXPECT_LT((res.surface_point - Vec3(1.03, 0.97, 0.0)).norm(), 1e-9);
        EXPECT_LT(res.triangle, grid.triangles.size());
      }
    }
  }
}

TEST(ProxyRenderer, SphereWallIsRadialWithMagnitudeStiffnessTimesDepth) {
  const TriangleMesh s = test::sphere(5);
  // The facets lie between the unit sphere and the sphere through their
  // nearest plane: that gap bounds how far the force may differ from K (1 - |x|).
  double inner = 1.0;
  for (const Tri& t : s.triangles) {
    const Vec3 n = (s.positions[t[1]] - s.positions[t[0]])
                       .cross(s.positions[t[2]] - s.positions[t[0]])
                       .normalized();
    inner = std::min(inner, n.dot(s.positions[t[0]]));
  }
  const double facet_gap = 1.0 - inner;
  const TriangleBvh bvh(s);
  for (double radius : {0.0, 0.1}) {
    double worst_plain = 0.0, worst_shaded = 0.0;
    for (bool shading : {false, true}) {
      ProxyRenderer r(s, bvh, frictionless(radius, shading));
      test::Lcg random{7};
      for (int trial = 0; trial < 60; ++trial) {
        const Vec3 dir = random.unit();
        const double depth = 0.02 + 0.08 * random();
        r.reset();
        const Vec3 device = (1.0 + radius - depth) * dir;
        const ProxyResult res = press(r, 1.5 * dir, device);
        ASSERT_TRUE(res.contact);
        EXPECT_NEAR(res.force.norm(), kK * depth, kK * (facet_gap + 1e-9)) << trial;
        (shading ? worst_shaded : worst_plain) =
            std::max(shading ? worst_shaded : worst_plain, angle_deg(res.force, dir));
        EXPECT_FALSE(inside_closed(s, res.proxy));
        EXPECT_NEAR(distance_to(s, res.proxy), radius, 1e-8);
      }
    }
    std::printf(
        "sphere(5), tool radius %.1f: force direction off radial by up to %.3f deg "
        "unshaded, %.3f deg shaded\n",
        radius, worst_plain, worst_shaded);
    EXPECT_LT(worst_plain, 3.0);   // a facet normal is at most ~2.5 deg off radial here
    EXPECT_LT(worst_shaded, 0.5);  // the vertex normals are nearly radial
    EXPECT_LT(worst_shaded, 0.5 * worst_plain);
  }
}

TEST(ProxyRenderer, NoForceOutOfContact) {
  const TriangleMesh s = test::sphere(3);
  for (double radius : {0.0, 0.1}) {
    ProxyOptions o;  // defaults: friction, damping and shading all on
    o.tool_radius = radius;
    ProxyRenderer r(s, o);
    test::Lcg random{3};
    for (int i = 0; i < 400; ++i) {
      // Anywhere beyond the tool's reach of the unit sphere (facets are inside
      // it): fresh points, then a path round the sphere that never touches it.
      const double a = 0.01 * i;
      const Vec3 p = i < 200 ? Vec3((1.0 + radius + 0.001 + random()) * random.unit())
                             : Vec3((1.0 + radius + 0.001) *
                                    Vec3(std::cos(a), std::sin(a) * 0.6, std::sin(a) * 0.8));
      if (i < 200) r.reset();
      const ProxyResult res = r.step(p, Vec3(0.1, 0.2, 0.3), 1e-3);
      ASSERT_FALSE(res.contact) << i;
      EXPECT_EQ(res.force, Vec3::Zero());
      EXPECT_EQ(res.normal, Vec3::Zero());
      EXPECT_EQ(res.triangle, kNoTriangle);
      EXPECT_EQ(res.proxy, p);
    }
    // In, then out again: the force goes back to exactly zero.
    const Vec3 dir = Vec3(0.3, -0.5, 0.8).normalized();
    r.reset();  // the circle ended elsewhere: do not jump through the sphere
    const ProxyResult in = press(r, (1.2 + radius) * dir, (0.95 + radius) * dir);
    EXPECT_TRUE(in.contact);
    EXPECT_GT(in.force.norm(), 0.0);
    EXPECT_GT(r.contact_time_s(), 0.0);
    const ProxyResult out = r.step((1.01 + radius) * dir, Vec3::Zero(), 1e-3);
    EXPECT_FALSE(out.contact);
    EXPECT_EQ(out.force, Vec3::Zero());
    EXPECT_EQ(r.contact_time_s(), 0.0);
  }
}

TEST(ProxyRenderer, StaticFrictionHoldsThenKineticFrictionSlides) {
  const TriangleMesh grid = test::flat_grid(8, 2.0);
  ProxyOptions o = frictionless();
  o.static_friction_n = 1.0;
  o.kinetic_friction = 0.3;
  const double depth = 0.02;  // F_N = 2 N, so mu_k F_N = 0.6 N < F_s
  const double kinetic = 0.3 * kK * depth;
  ProxyRenderer r(grid, o);
  const Vec3 start(0.5, 0.5, -depth);
  const ProxyResult landed = press(r, Vec3(0.5, 0.5, 0.3), start);
  ASSERT_TRUE(landed.contact);
  const Vec3 held = landed.proxy;
  bool slipped = false;
  double slip_at = 0.0;
  for (int i = 1; i <= 100; ++i) {
    const double s = 0.0007 * i;  // along +x; K s passes F_s between i = 14 and 15
    const ProxyResult res = r.step(start + Vec3(s, 0, 0), Vec3::Zero(), 1e-3);
    ASSERT_TRUE(res.contact);
    EXPECT_NEAR(res.force.z(), kK * depth, 1e-6);
    const Vec3 tangential(res.force.x(), res.force.y(), 0.0);
    if (!slipped && kK * s <= o.static_friction_n) {
      // Stick: the proxy does not move, the spring pulls back by K s.
      EXPECT_EQ(res.proxy, held) << s;
      EXPECT_FALSE(res.sliding);
      EXPECT_LT((tangential - Vec3(-kK * s, 0, 0)).norm(), 1e-9);
      continue;
    }
    if (!slipped) {
      slipped = true;
      slip_at = s;
    }
    // Slip: the proxy trails the device by mu_k F_N / K, the force is mu_k F_N.
    EXPECT_TRUE(res.sliding) << s;
    EXPECT_LT((tangential - Vec3(-kinetic, 0, 0)).norm(), 1e-6) << s;
    EXPECT_NEAR(res.proxy.x(), start.x() + s - kinetic / kK, 1e-8);
  }
  EXPECT_TRUE(slipped);
  EXPECT_NEAR(slip_at, 0.0007 * 15, 1e-12);
  // The hand stops: static friction keeps the last kinetic force, no slide.
  const Vec3 stop = start + Vec3(0.07, 0, 0);
  const ProxyResult still = r.step(stop, Vec3::Zero(), 1e-3);
  EXPECT_FALSE(still.sliding);
  EXPECT_NEAR(still.force.x(), -kinetic, 1e-6);
  // Back a little: it sticks while the spring unloads and reloads the other way.
  const Vec3 before = still.proxy;
  for (double back : {0.002, 0.008, 0.015}) {
    const ProxyResult res = r.step(stop - Vec3(back, 0, 0), Vec3::Zero(), 1e-3);
    EXPECT_EQ(res.proxy, before);
    EXPECT_NEAR(res.force.x(), kK * (before.x() - (stop.x() - back)), 1e-9);
  }
  const ProxyResult reverse = r.step(stop - Vec3(0.03, 0, 0), Vec3::Zero(), 1e-3);
  EXPECT_TRUE(reverse.sliding);
  EXPECT_NEAR(reverse.force.x(), kinetic, 1e-6);
}

TEST(ProxyRenderer, BreakawayNeedsTheKineticForceWhenItExceedsTheThreshold) {
  const TriangleMesh grid = test::flat_grid(4, 2.0);
  ProxyOptions o = frictionless();
  o.static_friction_n = 0.1;
  o.kinetic_friction = 0.5;  // mu_k F_N = 1 N at depth 0.02: above F_s
  ProxyRenderer r(grid, o);
  const Vec3 start(0.5, 0.5, -0.02);
  const Vec3 held = press(r, Vec3(0.5, 0.5, 0.3), start).proxy;
  ProxyResult res = r.step(start + Vec3(0.009, 0, 0), Vec3::Zero(), 1e-3);  // 0.9 N
  EXPECT_EQ(res.proxy, held);
  EXPECT_FALSE(res.sliding);
  res = r.step(start + Vec3(0.02, 0, 0), Vec3::Zero(), 1e-3);
  EXPECT_TRUE(res.sliding);
  EXPECT_NEAR(res.force.x(), -1.0, 1e-6);
}

TEST(ProxyRenderer, DampingOpposesTheVelocityAlongTheSurface) {
  const TriangleMesh grid = test::flat_grid(8, 2.0);
  ProxyOptions with = frictionless(0.05, true);
  with.static_friction_n = 0.2;
  with.kinetic_friction = 0.3;
  ProxyOptions without = with;
  with.damping = 0.5;
  ProxyRenderer a(grid, with), b(grid, without);
  const Vec3 v(0.3, -0.1, -0.2);  // sliding and pressing in
  const Vec3 v_t(0.3, -0.1, 0.0);
  for (int i = 0; i <= 60; ++i) {
    const Vec3 p = i == 0 ? Vec3(0.5, 0.5, 0.5) : Vec3(0.5 + 0.003 * i, 0.5 - 0.001 * i, 0.03);
    const ProxyResult ra = a.step(p, v, 1e-3), rb = b.step(p, v, 1e-3);
    ASSERT_EQ(ra.contact, rb.contact);
    ASSERT_EQ(ra.contact, i > 0);
    const Vec3 expected = ra.contact ? Vec3(-with.damping * v_t) : Vec3::Zero();
    EXPECT_LT((ra.force - rb.force - expected).norm(), 1e-12) << i;
  }
}

// Largest change of force direction between consecutive ticks while the
// device slides once round a great circle of `mesh` at `radius` from its centre.
struct Sweep {
  double largest_deg = 0.0;
  int contacts = 0;
};
Sweep slide_round(const TriangleMesh& mesh, const ProxyOptions& o, double radius, int ticks) {
  ProxyRenderer r(mesh, o);
  const Vec3 u = Vec3(1.0, 0.3, 0.2).normalized();
  const Vec3 w = u.cross(Vec3(0.1, 0.2, 1.0)).normalized().cross(u).normalized();
  r.step(1.5 * u, Vec3::Zero(), 1e-3);
  Sweep out;
  Vec3 previous = Vec3::Zero();
  for (int i = 0; i <= ticks; ++i) {
    const double a = 2.0 * M_PI * i / ticks;
    const ProxyResult res =
        r.step(radius * (std::cos(a) * u + std::sin(a) * w), Vec3::Zero(), 1e-3);
    out.contacts += res.contact;
    if (i > 0) out.largest_deg = std::max(out.largest_deg, angle_deg(previous, res.force));
    previous = res.force;
  }
  return out;
}

TEST(ProxyRenderer, ShadingRemovesForceDirectionJumpsOnAFacetedSphere) {
  const TriangleMesh s = test::sphere(3);  // 512 facets, ~11 degrees apart
  const int ticks = 4000;                  // 0.09 degrees of arc per tick
  const double step_deg = 360.0 / ticks;
  // Point tool, 0.03 deep; sphere tool of radius 0.1 (about half an edge), 0.03 deep.
  const Sweep point_plain = slide_round(s, frictionless(0.0, false), 0.97, ticks);
  const Sweep point_shaded = slide_round(s, frictionless(0.0, true), 0.97, ticks);
  const Sweep tool_plain = slide_round(s, frictionless(0.1, false), 1.07, ticks);
  const Sweep tool_shaded = slide_round(s, frictionless(0.1, true), 1.07, ticks);
  ProxyOptions uniform = frictionless(0.1, true);
  uniform.shading_options.sphere_weighting = SphereNormalWeighting::kUniform;
  const Sweep tool_uniform = slide_round(s, uniform, 1.07, ticks);
  std::printf(
      "sphere(3), %d ticks of %.3f deg: largest force direction change per tick\n"
      "  point tool:  unshaded %.3f deg, shaded %.3f deg (%.1fx less)\n"
      "  sphere tool: unshaded %.3f deg, shaded %.3f deg (%.1fx less), "
      "paper's uniform eq. 11 %.3f deg\n",
      ticks, step_deg, point_plain.largest_deg, point_shaded.largest_deg,
      point_plain.largest_deg / point_shaded.largest_deg, tool_plain.largest_deg,
      tool_shaded.largest_deg, tool_plain.largest_deg / tool_shaded.largest_deg,
      tool_uniform.largest_deg);
  for (const Sweep* sw : {&point_plain, &point_shaded, &tool_plain, &tool_shaded, &tool_uniform}) {
    EXPECT_EQ(sw->contacts, ticks + 1);
  }
  // The bare god-object jumps by about a facet angle at an edge; shaded, the
  // direction turns about as smoothly as the path itself.
  EXPECT_GT(point_plain.largest_deg, 5.0);
  EXPECT_LT(point_shaded.largest_deg, 6.0 * step_deg);
  EXPECT_GT(point_plain.largest_deg, 20.0 * point_shaded.largest_deg);
  // A sphere tool already rounds the edges (its centre rolls over them), so
  // shading gains less, but still several times; the paper's uniform eq. 11
  // is worse than no shading, since each vertex entering the tool turns it.
  EXPECT_LT(tool_shaded.largest_deg, 6.0 * step_deg);
  EXPECT_GT(tool_plain.largest_deg, 4.0 * tool_shaded.largest_deg);
  EXPECT_GT(tool_uniform.largest_deg, tool_plain.largest_deg);
}

TEST(ProxyRenderer, StepDoesNotAllocate) {
  // The counter works: a vector's growth is seen.
  const std::size_t before_check = t_allocations;
  {
    std::vector<int> v(1000, 1);
    EXPECT_EQ(v[999], 1);
  }
  ASSERT_GT(t_allocations, before_check);

  const TriangleMesh s = test::sphere(4);
  const TriangleBvh bvh(s);
  for (double radius : {0.0, 0.1}) {
    for (SphereNormalWeighting w :
         {SphereNormalWeighting::kSmooth, SphereNormalWeighting::kUniform}) {
      ProxyOptions o;  // friction, damping and shading on
      o.tool_radius = radius;
      o.stiffness = kK;
      o.shading_options.sphere_weighting = w;
      ProxyRenderer r(s, bvh, o);
      test::Lcg random{5};
      Vec3 device(0, 0, 1.5);
      int contacts = 0;
      const std::size_t before = t_allocations;
      for (int i = 0; i < 3000; ++i) {
        if (i == 1500) r.reset();
        device += 0.03 * random() * random.unit();
        if (device.norm() > 1.5) device *= 1.5 / device.norm();
        if (device.norm() < 0.7) device *= 0.7 / device.norm();
        contacts += r.step(device, Vec3(0.1, 0.0, -0.1), 1e-3).contact;
      }
      const std::size_t allocations = t_allocations - before;
      EXPECT_EQ(allocations, 0u) << "radius " << radius;
      EXPECT_GT(contacts, 300);
      EXPECT_LT(contacts, 2900);
    }
  }
}

TEST(ProxyRenderer, ResetForgetsTheContact) {
  const TriangleMesh grid = test::flat_grid(8, 2.0);
  ProxyOptions o = frictionless();
  o.static_friction_n = 5.0;  // sticks hard
  ProxyRenderer r(grid, o);
  const ProxyResult first = press(r, Vec3(0.5, 0.5, 0.2), Vec3(0.5, 0.5, -0.01));
  ASSERT_TRUE(first.contact);
  ProxyResult held = r.step(Vec3(0.52, 0.5, -0.01), Vec3::Zero(), 1e-3);
  EXPECT_EQ(held.proxy, first.proxy);  // stuck behind
  r.reset();
  EXPECT_EQ(r.contact_time_s(), 0.0);
  // Starting afresh below the surface: no force (no jolt) until the device
  // comes out; the proxy reported is the nearest surface point, not where it
  // was stuck.
  for (double z : {-0.04, -0.02, -0.3}) {
    const ProxyResult held_off = r.step(Vec3(1.5, 1.2, z), Vec3::Zero(), 1e-3);
    EXPECT_TRUE(held_off.held_off);
    EXPECT_FALSE(held_off.contact);
    EXPECT_EQ(held_off.force, Vec3::Zero());
    EXPECT_LT((held_off.proxy - Vec3(1.5, 1.2, 0.0)).norm(), 1e-8);
  }
  const ProxyResult out = r.step(Vec3(1.5, 1.2, 0.01), Vec3::Zero(), 1e-3);
  EXPECT_FALSE(out.held_off);
  EXPECT_FALSE(out.contact);
  const ProxyResult back = r.step(Vec3(1.5, 1.2, -0.04), Vec3::Zero(), 1e-3);
  ASSERT_TRUE(back.contact);
  EXPECT_LT((back.proxy - Vec3(1.5, 1.2, 0.0)).norm(), 1e-8);
  EXPECT_LT((back.force - Vec3(0, 0, kK * 0.04)).norm(), 1e-6);
}

TEST(ProxyRenderer, StartingWithinTheToolsReachTouchesAtOnce) {
  const TriangleMesh grid = test::flat_grid(8, 2.0);
  ProxyRenderer r(grid, frictionless(0.1));
  // Above the part but 0.04 inside the tool's reach: contact from the first step.
  const ProxyResult first = r.step(Vec3(1.2, 0.7, 0.06), Vec3::Zero(), 1e-3);
  EXPECT_FALSE(first.held_off);
  ASSERT_TRUE(first.contact);
  EXPECT_LT((first.force - Vec3(0, 0, kK * 0.04)).norm(), 1e-6);
  EXPECT_NEAR(first.proxy.z(), 0.1, 1e-8);
  // Inside the part: held off, even though the tool would reach out of it.
  r.reset();
  EXPECT_TRUE(r.step(Vec3(1.2, 0.7, -0.01), Vec3::Zero(), 1e-3).held_off);
}

TEST(ProxyRenderer, NonFiniteInputGivesZeroForceAndResets) {
  const TriangleMesh grid = test::flat_grid(4, 2.0);
  ProxyRenderer r(grid, frictionless());
  ASSERT_TRUE(press(r, Vec3(1, 1, 1), Vec3(1, 1, -0.1)).contact);
  const double nan = std::nan("");
  struct Input {
    Vec3 p, v;
    double dt;
  };
  const Input inputs[] = {{Vec3(nan, 1, 1), Vec3::Zero(), 1e-3},
                          {Vec3(1, 1, -0.1), Vec3(0, INFINITY, 0), 1e-3},
                          {Vec3(1, 1, -0.1), Vec3::Zero(), -1.0}};
  for (const Input& in : inputs) {
    const ProxyResult res = r.step(in.p, in.v, in.dt);
    EXPECT_FALSE(res.contact);
    EXPECT_EQ(res.force, Vec3::Zero());
    // Reset: the device is inside, so the wall stays off until it comes out.
    EXPECT_TRUE(r.step(Vec3(1, 1, -0.1), Vec3::Zero(), 1e-3).held_off);
    EXPECT_TRUE(press(r, Vec3(1, 1, 0.1), Vec3(1, 1, -0.1)).contact);
  }
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidInputError& e) {
    return e.what();
  }
  return "no InvalidInputError";
}

TEST(ProxyRenderer, BadOptionsAndMeshesAreRejected) {
  const TriangleMesh grid = test::flat_grid(2, 1.0);
  struct Bad {
    const char* field;
    void (*spoil)(ProxyOptions&);
  };
  const Bad bad[] = {
      {"tool_radius", [](ProxyOptions& o) { o.tool_radius = -0.1; }},
      {"tool_radius", [](ProxyOptions& o) { o.tool_radius = INFINITY; }},
      {"stiffness", [](ProxyOptions& o) { o.stiffness = 0.0; }},
      {"stiffness", [](ProxyOptions& o) { o.stiffness = std::nan(""); }},
      {"static_friction_n", [](ProxyOptions& o) { o.static_friction_n = -1.0; }},
      {"kinetic_friction", [](ProxyOptions& o) { o.kinetic_friction = -0.2; }},
      {"damping", [](ProxyOptions& o) { o.damping = -0.001; }},
      {"damping", [](ProxyOptions& o) { o.damping = INFINITY; }},
      {"sphere normal weighting",
       [](ProxyOptions& o) { o.shading_options.sphere_weighting = SphereNormalWeighting(7); }},
  };
  for (const Bad& b : bad) {
    ProxyOptions o;
    b.spoil(o);
    EXPECT_NE(message_of([&] { validate(o); }).find(b.field), std::string::npos) << b.field;
    EXPECT_NE(message_of([&] { ProxyRenderer r(grid, o); }).find(b.field), std::string::npos);
    ProxyRenderer good(grid);
    EXPECT_NE(message_of([&] { good.set_options(o); }).find(b.field), std::string::npos);
    EXPECT_EQ(good.options().stiffness, ProxyOptions{}.stiffness);  // unchanged
  }
  EXPECT_NO_THROW(validate(ProxyOptions{}));

  ProxyRenderer good(grid);
  ProxyOptions other;
  other.shading_options.vertex_weighting = VertexNormalWeighting::kArea;
  EXPECT_NE(message_of([&] { good.set_options(other); }).find("fixed"), std::string::npos);
  other = ProxyOptions{};
  other.tool_radius = 0.2;
  good.set_options(other);
  EXPECT_EQ(good.options().tool_radius, 0.2);

  const TriangleMesh empty;
  EXPECT_NE(message_of([&] { ProxyRenderer r(empty); }).find("no triangles"), std::string::npos);
  TriangleMesh broken = grid;
  broken.triangles.push_back({0, 1, 40});
  EXPECT_NE(message_of([&] { ProxyRenderer r(broken); }).find("vertex 40"), std::string::npos);
  TriangleMesh nan_vertex = grid;
  nan_vertex.positions[2].x() = std::nan("");
  EXPECT_NE(message_of([&] { ProxyRenderer r(nan_vertex); }).find("vertex 2"), std::string::npos);
  const TriangleMesh copy = grid;
  const TriangleBvh other_bvh(copy);
  EXPECT_NE(message_of([&] { ProxyRenderer r(grid, other_bvh); }).find("another mesh"),
            std::string::npos);
}

}  // namespace
}  // namespace shotpaint::haptics
