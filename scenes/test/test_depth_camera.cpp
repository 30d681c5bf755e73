// DepthCamera against an independent per-pixel reference: every pixel's ray
// is built here from the documented mount and intrinsics, intersected with
// each shape by convex minimisation + bisection (test_depth_reference.hpp),
// and the expected z-depth compared with the rendered uint16 mm.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "scenes/depth_camera.hpp"
#include "scenes/forest_generator.hpp"
#include "scenes/test/test_depth_reference.hpp"

namespace rappids {
namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Isometry3d body_pose(const Eigen::Vector3d& p, double yaw, double pitch = 0.0, double roll = 0.0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = p;
  return X;
}

// The test's own camera model (from the documentation, not the code): the
// optical centre 0.1 m ahead of the body origin along body x; the ray of
// pixel (u, v) through its centre has body-frame direction
// (1, -(u + 0.5 - cx) / fx, -(v + 0.5 - cy) / fy), whose forward component is
// 1, so its parameter t is the z-depth.
struct TestRay {
  Eigen::Vector3d o, d;
};
TestRay pixel_ray(const PinholeIntrinsics& K, const Eigen::Isometry3d& X_WB, int u, int v) {
  const Eigen::Vector3d d_B(1.0, -(u + 0.5 - K.cx) / K.fx, -(v + 0.5 - K.cy) / K.fy);
  return {X_WB * Eigen::Vector3d(0.1, 0.0, 0.0), X_WB.linear() * d_B};
}

struct Expected {
  bool ambiguous = false;  // a grazing ray or a depth at a range limit: skip
  int mm = 0;
  int shape = -1;          // first surface: index into the shape list, -1 ground / none
  bool too_near = false;   // first surface nearer than min_range
  bool on_cap = false;
};

// Conservative screen-space box of a cone (from its end-disc box) for culling.
struct PixelBox {
  bool all_in_front = false;
  double u0 = 0, u1 = 0, v0 = 0, v1 = 0;
};
PixelBox project_box(const PinholeIntrinsics& K, const Eigen::Isometry3d& X_WB, const Eigen::Vector3d& lo,
                     const Eigen::Vector3d& hi) {
  const Eigen::Isometry3d X_CW = (X_WB * DepthCameraSpec::default_X_BC()).inverse();
  PixelBox box;
  box.all_in_front = true;
  box.u0 = box.v0 = 1e300;
  box.u1 = box.v1 = -1e300;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d p_W((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(), (c & 4) ? hi.z() : lo.z());
    const Eigen::Vector3d p_C = X_CW * p_W;
    if (p_C.z() < 0.05) {
      box.all_in_front = false;
      return box;
    }
    const Eigen::Vector2d uv = K.project(p_C);
    box.u0 = std::min(box.u0, uv.x());
    box.u1 = std::max(box.u1, uv.x());
    box.v0 = std::min(box.v0, uv.y());
    box.v1 = std::max(box.v1, uv.y());
  }
  return box;
}

class Reference {
 public:
  Reference(const Forest& forest, const PinholeIntrinsics& K, const Eigen::Isometry3d& X_WB)
      : forest_(forest), K_(K), X_WB_(X_WB) {
    for (const Cone& c : forest.geometry.cones) {
      const double r = std::max(c.ra, c.rb);
      const Eigen::Vector3d lo = c.a.cwiseMin(c.b) - Eigen::Vector3d::Constant(r);
      const Eigen::Vector3d hi = c.a.cwiseMax(c.b) + Eigen::Vector3d::Constant(r);
      boxes_.push_back(project_box(K, X_WB, lo, hi));
    }
    for (const Sphere& s : forest.geometry.spheres) {
      const Eigen::Vector3d r = Eigen::Vector3d::Constant(s.radius);
      boxes_.push_back(project_box(K, X_WB, s.center - r, s.center + r));
    }
  }

  Expected at(int u, int v) const {
    const TestRay ray = pixel_ray(K_, X_WB_, u, v);
    const double tmax = K_.max_range * 1.5;
    Expected e;
    double best = std::numeric_limits<double>::infinity();
    const std::size_t n_cones = forest_.geometry.cones.size();
    for (std::size_t i = 0; i < n_cones + forest_.geometry.spheres.size(); ++i) {
      const PixelBox& b = boxes_[i];
      if (b.all_in_front && (u + 0.5 < b.u0 - 1 || u + 0.5 > b.u1 + 1 || v + 0.5 < b.v0 - 1 || v + 0.5 > b.v1 + 1))
        continue;
      const testing::ReferenceHit h =
          i < n_cones ? testing::reference_cone(forest_.geometry.cones[i], ray.o, ray.d, tmax)
                      : testing::reference_sphere(forest_.geometry.spheres[i - n_cones], ray.o, ray.d, tmax);
      if (std::abs(h.min_g) < 1e-5) e.ambiguous = true;
      if (h.t && *h.t < best) {
        best = *h.t;
        e.shape = static_cast<int>(i);
        e.on_cap = false;
        if (i < n_cones) {
          const Cone& c = forest_.geometry.cones[i];
          const double len = (c.b - c.a).norm();
          const double s = (ray.o + *h.t * ray.d - c.a).dot((c.b - c.a) / len);
          e.on_cap = s < 1e-7 || s > len - 1e-7;
        }
      }
    }
    std::optional<double> tg;
    if (forest_.geometry.ground.rough) {
      tg = testing::reference_ground(forest_.geometry.ground, ray.o, ray.d, std::min(best, tmax));
    } else {
      const double t = (forest_.geometry.ground.z0 - ray.o.z()) / ray.d.z();  // z = h / direction
      if (t > 0) tg = t;
    }
    if (tg && *tg < best) {
      best = *tg;
      e.shape = -1;
      e.on_cap = false;
    }
    if (std::isinf(best)) return e;
    // z-depth: t along a direction whose forward component is 1.
    const double z = best;
    if (std::abs(z - K_.min_range) < 1e-4 || std::abs(z - K_.max_range) < 1e-4) e.ambiguous = true;
    if (z >= K_.min_range && z <= K_.max_range) e.mm = static_cast<int>(std::lround(z * 1000.0));
    e.too_near = z < K_.min_range;
    return e;
  }

 private:
  const Forest& forest_;
  PinholeIntrinsics K_;
  Eigen::Isometry3d X_WB_;
  std::vector<PixelBox> boxes_;
};

struct Comparison {
  int compared = 0, ambiguous = 0, mismatches = 0, returns = 0;
  std::vector<int> pixels_per_shape;
  int cap_pixels = 0, ground_pixels = 0, too_near = 0;
};

Comparison compare_with_reference(const Forest& forest, const DepthImage& img, const PinholeIntrinsics& K,
                                  const Eigen::Isometry3d& X_WB, int step = 1) {
  const Reference ref(forest, K, X_WB);
  Comparison c;
  c.pixels_per_shape.assign(forest.geometry.cones.size() + forest.geometry.spheres.size(), 0);
  for (int v = 0; v < K.height; v += step) {
    for (int u = 0; u < K.width; u += step) {
      const Expected e = ref.at(u, v);
      if (e.ambiguous) {
        ++c.ambiguous;
        continue;
      }
      ++c.compared;
      const int got = img.at(u, v);
      const bool ok = (e.mm == 0) ? got == 0 : std::abs(got - e.mm) <= 1;
      if (!ok) {
        if (c.mismatches < 10)
          ADD_FAILURE() << "pixel (" << u << ", " << v << "): rendered " << got << " mm, expected " << e.mm
                        << " mm (shape " << e.shape << ")";
        ++c.mismatches;
      }
      if (e.too_near) ++c.too_near;
      if (e.mm != 0) {
        ++c.returns;
        if (e.shape >= 0) ++c.pixels_per_shape[e.shape]; else ++c.ground_pixels;
        if (e.on_cap) ++c.cap_pixels;
      }
    }
  }
  return c;
}

// A hand-built forest with one of each kind of shape, all in view from
// (0, 0, 1) looking along +x.
Forest shape_zoo() {
  Forest f;
  auto cone = [](Eigen::Vector3d a, Eigen::Vector3d b, double ra, double rb) {
    Cone c;
    c.a = a;
    c.b = b;
    c.ra = ra;
    c.rb = rb;
    return c;
  };
  f.geometry.cones.push_back(cone({4, 0.8, -0.5}, {4, 0.8, 12}, 0.25, 0.25));  // vertical trunk
  const Eigen::Vector3d lean(std::sin(8 * kDeg) * std::cos(30 * kDeg), std::sin(8 * kDeg) * std::sin(30 * kDeg),
                             std::cos(8 * kDeg));
  f.geometry.cones.push_back(cone({6, -1.5, -0.5}, Eigen::Vector3d(6, -1.5, -0.5) + 12 * lean, 0.2, 0.2));  // leaning
  f.geometry.cones.push_back(cone({8, 2.5, -0.5}, {8, 2.5, 10}, 0.35, 0.1));  // tapered
  f.geometry.cones.push_back(cone({7, 0.2, 1.3}, {3.0, 0.0, 1.1}, 0.08, 0.05));  // branch, tip cap facing the camera
  f.geometry.cones.push_back(cone({3, -0.8, -0.3}, {3, -0.8, 0.4}, 0.3, 0.3));  // stump, top cap seen from above
  Sphere s;
  s.center = Eigen::Vector3d(5, -2.5, 0.4);
  s.radius = 0.6;
  f.geometry.spheres.push_back(s);
  f.geometry.ground.z0 = 0.0;
  return f;
}

TEST(DepthCamera, ShapesMatchAnalyticDepth) {
  const Forest forest = shape_zoo();
  const EmbreeDevice device;
  const EmbreeScene scene(forest.geometry, device);
  DepthCamera camera;
  const PinholeIntrinsics& K = camera.spec().intrinsics;
  for (const Eigen::Isometry3d& X_WB :
       {body_pose({0, 0, 1}, 0.0), body_pose({0.3, 0.2, 1.2}, 6 * kDeg, 4 * kDeg, -3 * kDeg)}) {
    const DepthImage img = camera.render(scene, X_WB, 1);
    ASSERT_EQ(img.width, K.width);
    ASSERT_EQ(img.height, K.height);
    const Comparison c = compare_with_reference(forest, img, K, X_WB);
    EXPECT_EQ(c.mismatches, 0);
    EXPECT_LT(c.ambiguous, c.compared / 100);
    // Every shape, the caps and the ground were actually seen.
    for (std::size_t i = 0; i < c.pixels_per_shape.size(); ++i) EXPECT_GT(c.pixels_per_shape[i], 100) << "shape " << i;
    EXPECT_GT(c.cap_pixels, 100);
    EXPECT_GT(c.ground_pixels, 10000);
  }
}

TEST(DepthCamera, FlatGroundDepthIsHeightOverDirection) {
  Forest forest;  // no shapes
  forest.geometry.ground.z0 = 0.3;
  const EmbreeDevice device;
  const EmbreeScene scene(forest.geometry, device);
  DepthCamera camera;
  const PinholeIntrinsics& K = camera.spec().intrinsics;
  const Eigen::Isometry3d X_WB = body_pose({2, -1, 1.8}, 30 * kDeg, 15 * kDeg, 5 * kDeg);
  const DepthImage img = camera.render(scene, X_WB, 1);
  int hits = 0, zeros = 0;
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      const TestRay r = pixel_ray(K, X_WB, u, v);
      const double z = (forest.geometry.ground.z0 - r.o.z()) / r.d.z();  // h / (ray direction's z), per unit forward
      if (z > 0 && z <= K.max_range && std::abs(z - K.max_range) > 1e-4) {
        ASSERT_NEAR(img.at(u, v), z * 1000.0, 0.5 + 1e-3) << u << ", " << v;
        ++hits;
      } else if (std::abs(z - K.max_range) > 1e-4) {
        ASSERT_EQ(img.at(u, v), 0) << u << ", " << v;
        ++zeros;
      }
    }
  }
  EXPECT_GT(hits, 100000);
  EXPECT_GT(zeros, 10000);  // sky and ground beyond max_range
}

TEST(DepthCamera, ReportsZDepthNotRange) {
  Forest forest;
  const EmbreeDevice device;
  const EmbreeScene scene(forest.geometry, device);
  DepthCamera camera;
  const PinholeIntrinsics& K = camera.spec().intrinsics;
  const Eigen::Isometry3d X_WB = body_pose({0, 0, 1.5}, 0.0, 25 * kDeg);  // pitched down
  const DepthImage img = camera.render(scene, X_WB, 1);
  const Eigen::Vector3d o = X_WB * Eigen::Vector3d(0.1, 0, 0);
  const Eigen::Vector3d axis = X_WB.linear() * Eigen::Vector3d::UnitX();  // optical axis z_C in W
  int checked = 0;
  for (const auto& [u, v] : std::vector<std::pair<int, int>>{{0, 479}, {639, 479}, {0, 300}, {639, 300}, {320, 400}}) {
    // Range along the unit ray to the plane z = 0, and the ray's angle to the axis.
    const Eigen::Vector3d d_unit = pixel_ray(K, X_WB, u, v).d.normalized();
    const double range = -o.z() / d_unit.z();
    const double cos_angle = d_unit.dot(axis);
    ASSERT_GT(img.at(u, v), 0);
    EXPECT_NEAR(img.at(u, v), 1000.0 * range * cos_angle, 0.5 + 1e-3) << u << ", " << v;
    if (u != 320) {
      EXPECT_GT(1000.0 * range - img.at(u, v), 50.0) << "looks like range, not z-depth";
      ++checked;
    }
  }
  EXPECT_EQ(checked, 4);
}

TEST(DepthCamera, RoughGroundMatchesHeightField) {
  Forest forest;
  Ground& g = forest.geometry.ground;
  g.rough = true;
  g.origin = Eigen::Vector2d(-2, -6);
  g.cell = 0.5;
  g.nx = 21;  // x in [-2, 8]: beyond x = 8 the clamped edge continues
  g.ny = 25;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      g.heights.push_back(0.15 * std::sin(0.9 * i + 0.3 * j) + 0.1 * std::cos(0.5 * j - 0.2 * i));
  const EmbreeDevice device;
  const EmbreeScene scene(forest.geometry, device);
  EXPECT_TRUE(scene.rough_ground());
  DepthCamera camera;
  const PinholeIntrinsics& K = camera.spec().intrinsics;
  const Eigen::Isometry3d X_WB = body_pose({0, 0, 1.2}, 5 * kDeg, 10 * kDeg);
  const DepthImage img = camera.render(scene, X_WB, 1);
  int compared = 0, beyond_grid = 0, mismatches = 0;
  for (int v = 0; v < K.height; v += 2) {
    for (int u = 0; u < K.width; u += 2) {
      const TestRay r = pixel_ray(K, X_WB, u, v);
      const testing::GroundHit hit = testing::reference_ground_hit(g, r.o, r.d, K.max_range * 1.2, 0.005);
      const auto& t = hit.t;
      if (t && std::abs(*t - K.max_range) < 1e-3) continue;
      if (hit.min_clearance < 2e-3) continue;  // grazing the crest of a bump: either answer is right
      const int expected = (t && *t <= K.max_range) ? static_cast<int>(std::lround(*t * 1000.0)) : 0;
      const int got = img.at(u, v);
      if (expected == 0 ? got != 0 : std::abs(got - expected) > 1) {
        if (mismatches++ < 10) ADD_FAILURE() << u << ", " << v << ": got " << got << " expected " << expected;
      }
      ++compared;
      if (expected != 0 && (r.o + *t * r.d).x() > 8.0) ++beyond_grid;
    }
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(compared, 50000);
  EXPECT_GT(beyond_grid, 1000);  // the skirts were seen too
}

TEST(DepthCamera, RangeLimitsGiveZero) {
  const EmbreeDevice device;
  DepthCamera camera;
  const PinholeIntrinsics& K = camera.spec().intrinsics;
  {
    // Looking 45 deg down from 0.1 m: the ground's z-depth crosses min_range
    // (0.1 m) in the image; nearer pixels read 0.
    Forest forest;
    const EmbreeScene scene(forest.geometry, device);
    const Eigen::Isometry3d X_WB = body_pose({0, 0, 0.1 + 0.1 * std::sin(45 * kDeg)}, 0.0, 45 * kDeg);
    const DepthImage img = camera.render(scene, X_WB, 1);
    const Comparison c = compare_with_reference(forest, img, K, X_WB);
    EXPECT_EQ(c.mismatches, 0);
    EXPECT_GT(c.too_near, 20000);
    EXPECT_GT(c.returns, 20000);
  }
  {
    // A trunk 12 m away (beyond max_range) with the ground far below: no returns.
    Forest forest;
    forest.geometry.ground.z0 = -100.0;
    Cone far;
    far.a = Eigen::Vector3d(12, 1, -1);
    far.b = Eigen::Vector3d(12, 1, 3);
    far.ra = far.rb = 0.5;
    forest.geometry.cones = {far};
    const EmbreeScene scene(forest.geometry, device);
    const Eigen::Isometry3d X_WB = body_pose({0, 0, 1}, 0.0);
    const DepthImage img = camera.render(scene, X_WB, 1);
    int nonzero = 0, far_pixels = 0;
    for (auto v : img.mm) nonzero += v != 0;
    const Reference ref(forest, K, X_WB);
    for (int v = 0; v < K.height; v += 2)
      for (int u = 0; u < K.width; u += 2) far_pixels += ref.at(u, v).shape == 0;
    EXPECT_EQ(nonzero, 0);
    EXPECT_GT(far_pixels, 500);  // the trunk is in view, only out of range
  }
}

TEST(DepthCamera, MountLooksAlongBodyX) {
  const Eigen::Isometry3d X_BC = DepthCameraSpec::default_X_BC();
  EXPECT_TRUE(X_BC.linear().col(0).isApprox(-Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(X_BC.linear().col(1).isApprox(-Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(X_BC.linear().col(2).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(X_BC.translation().isApprox(Eigen::Vector3d(0.1, 0, 0)));
  // Body yawed 90 deg: looks along +y; a trunk at (0, 5) of radius 0.2 is
  // 5 - 0.1 - 0.2 = 4.7 m ahead of the optical centre.
  Forest forest;
  forest.geometry.ground.z0 = -50;
  Cone c;
  c.a = Eigen::Vector3d(0, 5, -1);
  c.b = Eigen::Vector3d(0, 5, 4);
  c.ra = c.rb = 0.2;
  forest.geometry.cones.push_back(c);
  const EmbreeDevice device;
  const EmbreeScene scene(forest.geometry, device);
  DepthCameraSpec spec;
  spec.intrinsics.width = 64;  // even size: the centre ray passes between pixels
  spec.intrinsics.height = 48;
  spec.intrinsics.cx = 32;
  spec.intrinsics.cy = 24;
  DepthCamera camera(spec);
  const DepthImage img = camera.render(scene, body_pose({0, 0, 1}, 90 * kDeg), 1);
  EXPECT_NEAR(img.at(32, 24), 4700, 1);
  EXPECT_NEAR(img.at(31, 23), 4700, 1);
}

TEST(DepthCamera, ByteIdenticalForAnyThreadCount) {
  ForestSpec spec;
  spec.density = 0.2;
  spec.bush_density = 0.05;
  spec.rough_ground = true;
  const Forest forest = generate_forest(spec, 11);
  const EmbreeDevice device;
  const EmbreeScene scene(forest.geometry, device);
  for (const auto noise : {DepthNoise::Kind::kOff, DepthNoise::Kind::kStereo}) {
    std::vector<DepthImage> images;
    for (int threads : {1, 2, 3, 1}) {
      DepthCameraSpec cs;
      cs.threads = threads;
      cs.noise.kind = noise;
      DepthCamera camera(cs);
      images.push_back(camera.render(scene, body_pose(forest.mission.start + Eigen::Vector3d(5, 0, 0), 3 * kDeg), 42));
    }
    for (std::size_t i = 1; i < images.size(); ++i) EXPECT_EQ(images[i].mm, images[0].mm) << "run " << i;
    int nonzero = 0;
    for (auto v : images[0].mm) nonzero += v != 0;
    EXPECT_GT(nonzero, 100000);
  }
}

TEST(DepthCamera, ImageIntoCallerBufferIsReused) {
  Forest forest;
  const EmbreeDevice device;
  const EmbreeScene scene(forest.geometry, device);
  DepthCamera camera;
  DepthImage img;
  camera.render(scene, body_pose({0, 0, 1}, 0.0), 1, img);
  const std::uint16_t* data = img.mm.data();
  const DepthImage first = img;
  camera.render(scene, body_pose({0, 0, 1.5}, 0.0), 2, img);
  EXPECT_EQ(img.mm.data(), data);  // no reallocation
  EXPECT_NE(img.mm, first.mm);
  camera.render(scene, body_pose({0, 0, 1}, 0.0), 1, img);
  EXPECT_EQ(img.mm, first.mm);
}

TEST(DepthCamera, SpecValidationNamesTheField) {
  auto expect_field = [](DepthCameraSpec spec, const std::string& field) {
    try {
      DepthCamera camera(spec);
      ADD_FAILURE() << "accepted bad " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  DepthCameraSpec s;
  s.threads = 0;
  expect_field(s, "threads");
  s = DepthCameraSpec{};
  s.intrinsics.max_range = 70.0;
  expect_field(s, "max_range");
  s = DepthCameraSpec{};
  s.intrinsics.fx = -1;
  expect_field(s, "fx");
  s = DepthCameraSpec{};
  s.noise.baseline_m = 0.0;
  expect_field(s, "baseline_m");
  s = DepthCameraSpec{};
  s.X_BC.linear() *= 2.0;
  expect_field(s, "X_BC");
  s = DepthCameraSpec{};
  s.intrinsics.min_range = 1e-4;
  expect_field(s, "min_range");
}

TEST(DepthCamera, SpecMessagesGiveTheValueInItsShortestForm) {
  auto message = [](const DepthCameraSpec& spec) {
    try {
      spec.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  DepthCameraSpec s;
  s.intrinsics.max_range = 70.25;
  EXPECT_EQ(message(s), "DepthCameraSpec.intrinsics.max_range must be <= 65.535 m (uint16 mm), got 70.25");
  s = DepthCameraSpec{};
  s.threads = 0;
  EXPECT_EQ(message(s), "DepthCameraSpec.threads must be >= 1, got 0");
  s = DepthCameraSpec{};
  s.X_BC.linear() *= 2.0;
  EXPECT_EQ(message(s), "DepthCameraSpec.X_BC must be a rigid transform (|R^T R - I| < 1e-9), got 3");
}

}  // namespace
}  // namespace rappids
