// EmbreeScene: native spheres are exact, hits report the right shape,
// invalid forests are rejected naming the shape, every kernel ISA gives
// bit-identical hits.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#if defined(__SSE__) || defined(__x86_64__)
#include <xmmintrin.h>
#endif

#include "scenes/embree_scene.hpp"
#include "scenes/forest_generator.hpp"
#include "scenes/random.hpp"
#include "scenes/test/test_depth_reference.hpp"

namespace rappids {
namespace {

Eigen::Vector3d random_unit(Rng& rng) {
  const double z = rng.uniform(-1.0, 1.0), phi = rng.uniform(0.0, 2.0 * M_PI);
  const double s = std::sqrt(1.0 - z * z);
  return {s * std::cos(phi), s * std::sin(phi), z};
}

TEST(EmbreeScene, SpheresAreExact) {
  Rng rng(3);
  Forest forest;
  forest.geometry.ground.z0 = -1e4;
  for (int i = 0; i < 30; ++i) {
    Sphere s;
    s.center = Eigen::Vector3d(rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-1, 2));
    s.radius = rng.uniform(0.2, 1.0);
    forest.geometry.spheres.push_back(s);
  }
  const EmbreeDevice device;
  const EmbreeScene scene(forest.geometry, device);
  EXPECT_EQ(scene.sphere_count(), 30u);
  RayCaster caster;
  int hits = 0;
  for (int o = 0; o < 20; ++o) {
    const Eigen::Vector3d origin(rng.uniform(-12, 12), rng.uniform(-12, 12), rng.uniform(0, 3));
    caster.reset(scene, origin);
    for (int r = 0; r < 300; ++r) {
      const Sphere& target = forest.geometry.spheres[rng.below(forest.geometry.spheres.size())];
      const Eigen::Vector3d d = (target.center + 1.2 * target.radius * random_unit(rng) - origin).normalized();
      // Reference: the nearest sphere by convex minimisation + bisection.
      std::optional<double> best;
      std::size_t best_i = 0;
      bool grazing = false, inside = false;
      for (std::size_t i = 0; i < forest.geometry.spheres.size(); ++i) {
        const auto h = testing::first_hit_convex(testing::sphere_inside_fn(forest.geometry.spheres[i], origin, d), 40.0);
        grazing |= std::abs(h.min_g) < 1e-5;
        inside |= (origin - forest.geometry.spheres[i].center).norm() < forest.geometry.spheres[i].radius;
        if (h.t && (!best || *h.t < *best)) {
          best = h.t;
          best_i = i;
        }
      }
      if (grazing || inside) continue;
      const RayHit got = caster.intersect1(d, 40.0);
      if (!best) {
        EXPECT_EQ(got.kind, HitKind::kNone);
        continue;
      }
      ASSERT_EQ(got.kind, HitKind::kSphere);
      EXPECT_EQ(got.index, best_i);
      EXPECT_NEAR(got.t, *best, 1e-5 * (1 + *best));
      ++hits;
    }
  }
  EXPECT_GT(hits, 3000);
}

TEST(EmbreeScene, HitsNameTheShape) {
  Forest forest;
  for (int i = 0; i < 5; ++i) {
    Cone c;
    c.a = Eigen::Vector3d(3.0 + 2 * i, 0, -0.5);
    c.b = Eigen::Vector3d(3.0 + 2 * i, 0, 8.0);  // split into several segments
    c.ra = c.rb = 0.2;
    forest.geometry.cones.push_back(c);
  }
  Sphere s;
  s.center = Eigen::Vector3d(0, 4, 1);
  s.radius = 0.5;
  forest.geometry.spheres.push_back(s);
  const EmbreeDevice device;
  const EmbreeScene scene(forest.geometry, device);
  EXPECT_EQ(scene.cone_count(), 5u);
  EXPECT_GT(scene.cone_segment_count(), 5u);
  RayCaster caster;
  // From above each trunk, looking down onto its top cap: index i.
  for (std::uint32_t i = 0; i < 5; ++i) {
    caster.reset(scene, Eigen::Vector3d(3.0 + 2 * i, 0.05, 9.0));
    const RayHit h = caster.intersect1(Eigen::Vector3d(0, 0, -1), 20.0);
    EXPECT_EQ(h.kind, HitKind::kCone);
    EXPECT_EQ(h.index, i);
    EXPECT_NEAR(h.t, 1.0, 1e-6);
  }
  caster.reset(scene, Eigen::Vector3d(0, 0, 1));
  RayHit h = caster.intersect1(Eigen::Vector3d(0, 1, 0), 20.0);
  EXPECT_EQ(h.kind, HitKind::kSphere);
  EXPECT_EQ(h.index, 0u);
  EXPECT_NEAR(h.t, 3.5, 1e-5);
  h = caster.intersect1(Eigen::Vector3d(0, -1, -1), 20.0);
  EXPECT_EQ(h.kind, HitKind::kGround);
  EXPECT_NEAR(h.t, 1.0, 1e-6);
  h = caster.intersect1(Eigen::Vector3d(0, -1, 1), 20.0);
  EXPECT_EQ(h.kind, HitKind::kNone);
  EXPECT_TRUE(std::isinf(h.t));
  h = caster.intersect1(Eigen::Vector3d(1, 0, 0), 20.0);
  EXPECT_EQ(h.index, 0u);
  EXPECT_NEAR(h.t, 2.8, 1e-6);
}

TEST(EmbreeScene, RejectsDegenerateShapesNamingThem) {
  const EmbreeDevice device;
  auto expect_message = [&](const Forest& f, const std::string& part) {
    try {
      const EmbreeScene scene(f.geometry, device);
      ADD_FAILURE() << "accepted: " << part;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  Forest f;
  f.geometry.cones.resize(3);
  f.geometry.cones[1].b = f.geometry.cones[1].a;
  expect_message(f, "cones[1]");
  f.geometry.cones[1] = Cone{};
  f.geometry.cones[2].rb = -0.1;
  expect_message(f, "SceneGeometry.cones[2].rb must be finite and > 0, got -0.1");  // shortest, not -0.100000
  f.geometry.cones[2] = Cone{};
  f.geometry.spheres.resize(1);
  f.geometry.spheres[0].radius = 0.0;
  expect_message(f, "spheres[0].radius");
  f.geometry.spheres.clear();
  f.geometry.ground.rough = true;
  f.geometry.ground.nx = 3;
  f.geometry.ground.ny = 3;
  f.geometry.ground.heights.assign(8, 0.0);
  expect_message(f, "SceneGeometry.ground.heights must hold nx*ny = 9 values, got 8");
  f.geometry.ground.heights.assign(9, 0.0);
  f.geometry.ground.heights[4] = NAN;
  expect_message(f, "SceneGeometry.ground.heights[4] must be finite, got nan");
  EmbreeSceneOptions opt;
  opt.kernel_isa = "neon";
  try {
    const EmbreeScene scene(SceneGeometry{}, device, opt);
    ADD_FAILURE() << "accepted kernel_isa neon";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "EmbreeSceneOptions.kernel_isa must be one of auto, sse2, avx2, avx512, got \"neon\"");
  }
}

TEST(EmbreeScene, EveryKernelIsaGivesBitIdenticalHits) {
  ForestSpec spec;
  spec.density = 0.3;
  const Forest forest = generate_forest(spec, 5);
  const EmbreeDevice device;
  std::vector<std::string> isas;
  for (const char* isa : {"sse2", "avx2", "avx512"}) {
    EmbreeSceneOptions opt;
    opt.kernel_isa = isa;
    try {
      const EmbreeScene probe(SceneGeometry{}, device, opt);
      isas.push_back(isa);
    } catch (const std::invalid_argument&) {
      // not supported on this CPU
    }
  }
  ASSERT_FALSE(isas.empty());
  EXPECT_EQ(isas.front(), "sse2");
  std::vector<std::vector<float>> results;
  for (const std::string& isa : isas) {
    EmbreeSceneOptions opt;
    opt.kernel_isa = isa;
    const EmbreeScene scene(forest.geometry, device, opt);
    EXPECT_EQ(std::string(scene.kernel_isa()), isa);
    RayCaster caster;
    Rng rng(8);
    std::vector<float> t;
    for (int o = 0; o < 20; ++o) {
      caster.reset(scene, Eigen::Vector3d(rng.uniform(0, 40), rng.uniform(-10, 10), rng.uniform(0.5, 3)));
      for (int p = 0; p < 50; ++p) {
        RayPacket16 rays;
        const Eigen::Vector3d base = random_unit(rng);
        for (int k = 0; k < 16; ++k) {
          const Eigen::Vector3d d = base + 0.01 * Eigen::Vector3d(k % 4, k / 4, 0);
          rays.dx[k] = static_cast<float>(d.x());
          rays.dy[k] = static_cast<float>(d.y());
          rays.dz[k] = static_cast<float>(d.z());
          rays.tmax[k] = 15.0f;
          rays.active[k] = (k == 5 && p % 3 == 0) ? 0 : -1;
        }
        RayHits16 hits;
        caster.intersect16(rays, hits);
        t.insert(t.end(), hits.t, hits.t + 16);
      }
    }
    results.push_back(t);
  }
  for (std::size_t i = 1; i < results.size(); ++i) {
    ASSERT_EQ(results[i].size(), results[0].size());
    for (std::size_t k = 0; k < results[0].size(); ++k)
      ASSERT_EQ(std::memcmp(&results[i][k], &results[0][k], sizeof(float)), 0) << isas[i] << " ray " << k;
  }
  int finite = 0;
  for (float t : results[0]) finite += std::isfinite(t);
  EXPECT_GT(finite, 2000);
}

#if defined(__SSE__) || defined(__x86_64__)
TEST(EmbreeScene, ScopedFlushDenormalsSetsAndRestoresModes) {
  const unsigned before = _mm_getcsr();
  {
    ScopedFlushDenormals ftz;
    EXPECT_EQ(_mm_getcsr() & 0x8040u, 0x8040u);  // FTZ and DAZ on
    volatile float tiny = 1e-38f;
    volatile float product = tiny * 1e-3f;  // a denormal result is flushed to 0
    EXPECT_EQ(product, 0.0f);
  }
  EXPECT_EQ(_mm_getcsr(), before);
}
#endif

}  // namespace
}  // namespace rappids
