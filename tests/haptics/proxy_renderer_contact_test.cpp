// The proxy against awkward geometry: closed meshes it must never end up
// inside, thin plates, concave corners, and coherence that must still find
// the true closest triangle.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "geometry/paint_test_meshes.h"
#include "geometry/test_meshes.h"
#include "haptics/lcg.h"
#include "haptics/proxy_test_support.h"
#include "shotpaint/geometry/paint/triangle_bvh.h"
#include "shotpaint/haptics/proxy_renderer.h"

namespace shotpaint::haptics {
namespace {

using namespace proxy_test;

TEST(ProxyRenderer, ProxyNeverEndsInsideAClosedMesh) {
  struct Case {
    const char* name;
    TriangleMesh mesh;
    int deep_ticks;  // at least this many ticks with the device inside the part
  };
  const Case cases[] = {{"sphere(3)", test::sphere(3), 100},
                        {"box", test::box(Vec3(-0.5, -0.4, -0.3), Vec3(0.5, 0.4, 0.3)), 100},
                        {"plate", test::box(Vec3(-0.6, -0.6, -0.01), Vec3(0.6, 0.6, 0.01)), 1},
                        {"torus", torus(0.35, 24, 12), 20}};
  for (const Case& c : cases) {
    ASSERT_EQ(test::census(c.mesh).boundary, 0u) << c.name;
    for (double radius : {0.0, 0.05}) {
      ProxyOptions o;  // defaults, friction included
      o.tool_radius = radius;
      o.stiffness = kK;
      ProxyRenderer r(c.mesh, o);
      test::Lcg random{11};
      Vec3 device(0, 0, 2);
      int contacts = 0, deep = 0;
      for (int i = 0; i < 1500; ++i) {
        // Mostly hand-sized moves, sometimes a jump right through the part.
        const double reach = random() < 0.1 ? 1.0 : 0.05;
        device += reach * random() * random.unit();
        device = device.cwiseMax(Vec3::Constant(-1.6)).cwiseMin(Vec3::Constant(1.6));
        const ProxyResult res = r.step(device, Vec3::Zero(), 1e-3);
        contacts += res.contact;
        deep += inside_closed(c.mesh, device);
        const double d = distance_to(c.mesh, res.proxy);
        ASSERT_FALSE(inside_closed(c.mesh, res.proxy) && d > 1e-7)
            << c.name << " radius " << radius << " tick " << i;
        ASSERT_GE(d, radius - 1e-7) << c.name << " radius " << radius << " tick " << i;
        if (!res.contact) {
          ASSERT_EQ(res.force, Vec3::Zero());
        } else {
          ASSERT_GE(res.force.dot(res.normal), -1e-9);  // never pulls in
        }
      }
      EXPECT_GT(contacts, 50) << c.name;
      EXPECT_GE(deep, c.deep_ticks) << c.name;
    }
  }
}

TEST(ProxyRenderer, DoesNotPopThroughAThinPlate) {
  const TriangleMesh plate = test::box(Vec3(0, 0, -0.01), Vec3(2, 2, 0.01));
  for (double radius : {0.0, 0.05}) {
    // Slowly right through the plate and beyond.
    ProxyRenderer slow(plate, frictionless(radius, true));
    slow.step(Vec3(1, 1, 0.5), Vec3::Zero(), 1e-3);
    for (double z = 0.5; z > -0.3; z -= 0.004) {
      const ProxyResult res = slow.step(Vec3(1.01, 0.99, z), Vec3::Zero(), 1e-3);
      const double depth = 0.01 + radius - z;
      if (depth <= 0.0) continue;
      ASSERT_TRUE(res.contact) << z;
      EXPECT_LT((res.force - Vec3(0, 0, kK * depth)).norm(), 1e-6) << z;
      EXPECT_GE(res.proxy.z(), 0.01 + radius);
    }
    // In one tick from above to below.
    ProxyRenderer fast(plate, frictionless(radius, false));
    const ProxyResult res = press(fast, Vec3(1, 1, 0.5), Vec3(1.2, 0.9, -0.2));
    ASSERT_TRUE(res.contact);
    EXPECT_GE(res.proxy.z(), 0.01 + radius);
    EXPECT_GT(res.force.z(), 0.0);
    EXPECT_LT(angle_deg(res.force, Vec3::UnitZ()), 1e-6);
    EXPECT_NEAR(res.force.z(), kK * (0.21 + radius), 1e-6);
  }
}

TEST(ProxyRenderer, ConcaveCornerHoldsTheProxyAgainstBothWalls) {
  const TriangleMesh inside = room(Vec3(0, 0, 0), Vec3(1, 1, 1));
  for (double radius : {0.0, 0.1}) {
    ProxyRenderer r(inside, frictionless(radius, false));
    r.step(Vec3(0.5, 0.5, 0.5), Vec3::Zero(), 1e-3);
    ProxyResult res = r.step(Vec3(0.5, 0.5, radius - 0.03), Vec3::Zero(), 1e-3);
    ASSERT_TRUE(res.contact);
    EXPECT_LT((res.force - Vec3(0, 0, kK * 0.03)).norm(), 1e-6);
    for (double x = 0.5; x >= radius - 0.02 - 1e-12; x -= 0.01) {
      res = r.step(Vec3(x, 0.5, radius - 0.03), Vec3::Zero(), 1e-3);
      ASSERT_TRUE(res.contact) << x;
    }
    // Both walls push: F = K (0.02, 0, 0.03) with the proxy in the corner.
    EXPECT_LT((res.force - kK * Vec3(0.02, 0, 0.03)).norm(), 1e-6) << radius;
    EXPECT_LT((res.proxy - Vec3(radius, 0.5, radius)).norm(), 1e-7);
  }
}

TEST(ProxyRenderer, ContactTriangleIsTheTrueClosestDespiteCoherence) {
  const TriangleMesh s = test::sphere(4);
  for (double radius : {0.0, 0.08}) {
    ProxyOptions o;
    o.tool_radius = radius;
    o.stiffness = kK;
    ProxyRenderer r(s, o);
    r.step(Vec3(0, 0, 2), Vec3::Zero(), 1e-3);
    int checked = 0;
    for (int i = 0; i <= 3000; ++i) {
      const double a = 0.004 * i;  // a spiral over the sphere
      const Vec3 dir(std::sin(a) * std::cos(7 * a), std::sin(a) * std::sin(7 * a), std::cos(a));
      const ProxyResult res = r.step((0.96 + radius) * dir, Vec3::Zero(), 1e-3);
      ASSERT_TRUE(res.contact) << i;
      const Tri& t = s.triangles[res.triangle];
      const double d = std::sqrt(closest_point_on_triangle(res.proxy, s.positions[t[0]],
                                                           s.positions[t[1]], s.positions[t[2]])
                                     .distance_squared);
      EXPECT_NEAR(d, distance_to(s, res.proxy), 1e-12) << i;
      ++checked;
    }
    EXPECT_EQ(checked, 3001);
  }
}

}  // namespace
}  // namespace shotpaint::haptics
