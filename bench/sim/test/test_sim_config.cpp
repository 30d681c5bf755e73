// Bad configurations throw std::invalid_argument naming the bad field (and
// the value); enum names round-trip and unknown names list the valid ones.
#include <gtest/gtest.h>

#include <functional>
#include <stdexcept>
#include <string>

#include "bench/sim/vehicle.hpp"
#include "bench/sim/yaw_policy.hpp"

namespace rappids {
namespace {

// Expects `f` to throw std::invalid_argument whose message contains every needle.
void expect_invalid(const std::function<void()>& f, std::initializer_list<const char*> needles) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning " << *needles.begin();
  } catch (const std::invalid_argument& e) {
    for (const char* n : needles) EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what();
  }
}

void expect_bad_vehicle(const std::function<void(VehicleConfig&)>& edit, std::initializer_list<const char*> needles) {
  VehicleConfig cfg;
  edit(cfg);
  expect_invalid([&] { cfg.validate(); }, needles);
  // The vehicle refuses it too.
  expect_invalid([&] { Vehicle v(cfg, 1, RigidBodyState{}); }, needles);
}

TEST(SimConfig, DefaultsAreValid) {
  EXPECT_NO_THROW(VehicleConfig{}.validate());
  EXPECT_NO_THROW(Vehicle(VehicleConfig{}, 1, RigidBodyState{}));
  EXPECT_NO_THROW(YawPolicyConfig{}.validate());
}

TEST(SimConfig, BadFieldsAreNamed) {
  expect_bad_vehicle([](VehicleConfig& c) { c.vehicle.mass_kg = -2.4; }, {"VehicleParams.mass_kg", "-2.4"});
  expect_bad_vehicle([](VehicleConfig& c) { c.vehicle.motor_mass_kg = 1.0; }, {"VehicleParams.motor_mass_kg"});
  expect_bad_vehicle([](VehicleConfig& c) { c.vehicle.body_size_m.y() = 0.0; }, {"VehicleParams.body_size_m.y"});
  expect_bad_vehicle([](VehicleConfig& c) { c.vehicle.drag_area_m2.z() = -1.0; }, {"VehicleParams.drag_area_m2.z"});
  expect_bad_vehicle([](VehicleConfig& c) { c.motor.curve.c0 = 0.0; }, {"MotorParams.curve.c0"});
  expect_bad_vehicle([](VehicleConfig& c) { c.motor.curve.c1 = -0.2; }, {"MotorParams.curve.c1"});
  expect_bad_vehicle([](VehicleConfig& c) { c.motor.time_constant_s = std::nan(""); }, {"MotorParams.time_constant_s", "nan"});
  expect_bad_vehicle([](VehicleConfig& c) { c.motor.propulsion_efficiency = 1.5; }, {"MotorParams.propulsion_efficiency"});
  expect_bad_vehicle([](VehicleConfig& c) { c.battery.capacity_Ah = 0.0; }, {"BatteryParams.capacity_Ah"});
  expect_bad_vehicle([](VehicleConfig& c) { c.battery.initial_soc = 1.2; }, {"BatteryParams.initial_soc", "1.2"});
  expect_bad_vehicle([](VehicleConfig& c) { c.battery.ocv_volts.pop_back(); }, {"BatteryParams.ocv_volts"});
  expect_bad_vehicle([](VehicleConfig& c) { c.battery.ocv_volts[3] = 14.0; }, {"BatteryParams.ocv_volts[3]"});
  expect_bad_vehicle([](VehicleConfig& c) { c.imu.accel_noise_sigma = -0.1; }, {"ImuParams.accel_noise_sigma"});
  expect_bad_vehicle([](VehicleConfig& c) { c.imu.gyro_vibration_amplitude.x() = -1; }, {"ImuParams.gyro_vibration_amplitude.x"});
  expect_bad_vehicle([](VehicleConfig& c) { c.estimator.velocity_sigma_m_s = -1; }, {"StateEstimatorNoise.velocity_sigma_m_s"});
  expect_bad_vehicle([](VehicleConfig& c) { c.controller.position_kp.z() = 0.0; }, {"ControllerGains.position_kp.z"});
  expect_bad_vehicle([](VehicleConfig& c) { c.controller.max_tilt_rad = 2.0; }, {"ControllerGains.max_tilt_rad"});
  expect_bad_vehicle([](VehicleConfig& c) { c.adaptation.km_max = 0.5; }, {"ThrustAdaptationConfig.km_max"});
  expect_bad_vehicle([](VehicleConfig& c) { c.adaptation.fit_voltage_max_V = 10.0; }, {"ThrustAdaptationConfig.fit_voltage_max_V"});
  expect_bad_vehicle([](VehicleConfig& c) { c.adaptation.fit_points = 1; }, {"ThrustAdaptationConfig.fit_points"});
  expect_bad_vehicle([](VehicleConfig& c) { c.physics_dt_s = 0.002; }, {"VehicleConfig.physics_dt_s", "0.002"});
  expect_bad_vehicle([](VehicleConfig& c) { c.control_dt_s = 0.0; }, {"VehicleConfig.control_dt_s"});
  YawPolicyConfig y;
  y.hold_distance_m = -1.0;
  expect_invalid([&] { y.validate(); }, {"YawPolicyConfig.hold_distance_m"});
  MassProperties m;
  m.inertia_B(0, 0) = -1.0;
  expect_invalid([&] { m.validate(); }, {"MassProperties.inertia_B"});
}

TEST(SimConfig, BadStepArgumentsAreRejected) {
  Vehicle v(VehicleConfig{}, 1, RigidBodyState{});
  expect_invalid([&] { v.step_physics(0.0); }, {"dt"});
  expect_invalid([&] { v.step_physics(-0.01); }, {"dt"});
  v.step_control(ControlReference{}, 1.0);
  expect_invalid([&] { v.step_control(ControlReference{}, 0.5); }, {"t", "0.5"});
}

TEST(SimConfig, EnumNamesRoundTripAndUnknownNamesListTheValidOnes) {
  for (auto s : {AccelerationSource::kImu, AccelerationSource::kThrustCommand, AccelerationSource::kTruth})
    EXPECT_EQ(acceleration_source_from_string(to_string(s)), s);
  EXPECT_EQ(to_string(AccelerationSource::kThrustCommand), "thrust-command");
  for (auto m : {YawMode::kGoal, YawMode::kFixed}) EXPECT_EQ(yaw_mode_from_string(to_string(m)), m);
  for (auto m : {ThrustAdaptationMode::kOff, ThrustAdaptationMode::kKv, ThrustAdaptationMode::kKvKm})
    EXPECT_EQ(thrust_adaptation_mode_from_string(to_string(m)), m);
  EXPECT_EQ(to_string(ThrustAdaptationMode::kKvKm), "kv+km");
  expect_invalid([] { acceleration_source_from_string("IMU"); }, {"'IMU'", "imu, thrust-command, truth"});
  expect_invalid([] { yaw_mode_from_string("north"); }, {"'north'", "goal, fixed"});
  expect_invalid([] { thrust_adaptation_mode_from_string("km"); }, {"'km'", "off, kv, kv+km"});
}

}  // namespace
}  // namespace rappids
