// The RAII Embree device: configuration errors and Embree-reported errors
// become exceptions; handles are movable and scenes outlive their device.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "scenes/embree_device.hpp"
#include "scenes/embree_scene.hpp"
#include "scenes/forest.hpp"

namespace rappids {
namespace {

TEST(EmbreeDevice, DefaultConfigWorks) {
  const EmbreeDevice device;
  EXPECT_EQ(device.config(), "threads=1");
  EXPECT_GE(device.embree_version(), 31300);
  EXPECT_LT(device.embree_version(), 40000);
  EXPECT_EQ(device.property(0), device.embree_version());  // RTC_DEVICE_PROPERTY_VERSION
}

TEST(EmbreeDevice, InvalidConfigThrowsNamingIt) {
  for (const std::string config : {"threads=abc", "threads=1,set_affinity=xyz", "verbose=abc"}) {
    try {
      const EmbreeDevice device(config);
      ADD_FAILURE() << "accepted " << config;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(config), std::string::npos) << e.what();
    }
  }
}

TEST(EmbreeDevice, EmbreeErrorCallbackBecomesException) {
  const EmbreeDevice device;
  try {
    device.property(987654);  // no such property: Embree reports an invalid argument
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("987654"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Embree error"), std::string::npos) << e.what();
  }
  // The error was consumed: the device still works.
  EXPECT_GE(device.embree_version(), 31300);
}

TEST(EmbreeDevice, MovableAndScenesOutliveIt) {
  Forest forest;
  Cone c;
  c.a = Eigen::Vector3d(5, 0, -1);
  c.b = Eigen::Vector3d(5, 0, 3);
  c.ra = c.rb = 0.5;
  forest.geometry.cones.push_back(c);
  forest.geometry.ground.z0 = -10;
  std::unique_ptr<EmbreeScene> scene;
  {
    EmbreeDevice a;
    EmbreeDevice b(std::move(a));
    EmbreeDevice d("threads=1,verbose=0");
    d = std::move(b);
    scene = std::make_unique<EmbreeScene>(forest.geometry, d);
  }  // every device handle destroyed here
  RayCaster caster;
  caster.reset(*scene, Eigen::Vector3d(0, 0, 1));
  const RayHit h = caster.intersect1(Eigen::Vector3d(1, 0, 0), 100.0);
  EXPECT_EQ(h.kind, HitKind::kCone);
  EXPECT_NEAR(h.t, 4.5, 1e-6);
  EmbreeScene moved(std::move(*scene));
  caster.reset(moved, Eigen::Vector3d(0, 0, 1));
  EXPECT_NEAR(caster.intersect1(Eigen::Vector3d(1, 0, 0), 100.0).t, 4.5, 1e-6);
}

}  // namespace
}  // namespace rappids
