#include "bench/sim/vehicle.hpp"

#include <cmath>
#include <stdexcept>

#include "scenes/check.hpp"
#include "scenes/random.hpp"

namespace rappids {

void VehicleConfig::validate() const {
  vehicle.validate();
  motor.validate();
  battery.validate();
  imu.validate();
  estimator.validate();
  controller.validate();
  adaptation.validate();
  check::in_range("VehicleConfig.physics_dt_s", physics_dt_s, 1e-6, 1e-3);
  check::in_range("VehicleConfig.control_dt_s", control_dt_s, 1e-4, 1.0);
}

namespace {

MassProperties mass_properties(const VehicleConfig& c) {
  c.validate();
  MassProperties m;
  m.mass_kg = c.vehicle.mass_kg;
  m.inertia_B = c.vehicle.inertia_B();
  m.gravity_W = c.vehicle.gravity_W();
  return m;
}

}  // namespace

Vehicle::Vehicle(const VehicleConfig& config, std::uint64_t seed, const RigidBodyState& initial, MotorStart start)
    : config_(config),
      layout_(config.vehicle.motor_layout()),
      drag_quad_(config.vehicle.quadratic_drag_N_s2_m2()),
      body_(mass_properties(config), initial),
      motors_(config.motor),
      battery_(config.battery),
      imu_(config.imu, derive_seed({seed, purpose(SeedPurpose::kImuNoise)})),
      estimator_(config.estimator, derive_seed({seed, purpose(SeedPurpose::kStateNoise)})),
      controller_(config.controller, config.vehicle, config.motor),
      adaptation_(config.adaptation, config.motor, config.vehicle.mass_kg, config.vehicle.gravity_m_s2) {
  const double m = config_.vehicle.mass_kg;
  const double f_hover = m * config_.vehicle.gravity_m_s2 / kMotorCount;
  if (start == MotorStart::kHover) {
    motors_.set_thrusts({f_hover, f_hover, f_hover, f_hover});
  }
  battery_.set_load(motors_.electrical_power_W(config_.vehicle.air_density_kg_m3, config_.vehicle.disk_area_m2()));
  if (start == MotorStart::kHover) {
    const double u = config_.motor.curve.command(f_hover, config_.motor.true_gain(battery_.terminal_voltage_V()));
    motors_.set_commands({u, u, u, u});
  }
  adaptation_.update_voltage(battery_.terminal_voltage_V());
  collective_ = 0.0;
  for (double f : motors_.thrusts()) collective_ += f;
  model_thrust_mean_ = collective_ / kMotorCount;
  last_control_.motor_commands = motors_.commands();
  last_control_.motor_thrusts = motors_.thrusts();
  last_control_.collective_thrust_N = collective_;
  estimate_ = body_.state();
  const Wrench w0 = wrench_of(motors_.thrusts(), body_.state());
  a_true_W_ = body_.acceleration_W(w0);
  imu_sample_.t = 0.0;
  imu_sample_.specific_force_B = body_.state().q_WB.conjugate() * (w0.force_W / m);
  imu_sample_.angular_velocity_B = body_.state().w_B;
}

Wrench Vehicle::wrench_of(const MotorArray& f, const RigidBodyState& x) const {
  const VehicleParams& vp = config_.vehicle;
  Wrench w;
  double total = 0.0, yaw = 0.0;
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  for (int i = 0; i < kMotorCount; ++i) {
    total += f[i];
    torque += layout_[i].p_B.cross(Eigen::Vector3d(0.0, 0.0, f[i]));
    yaw += layout_[i].yaw_sign * f[i];
  }
  torque.z() += config_.motor.torque_coefficient_m * yaw;
  const Eigen::Vector3d v_B = x.q_WB.conjugate() * x.v_W;  // still air
  Eigen::Vector3d force_B(0.0, 0.0, total);
  for (int i = 0; i < 3; ++i) force_B[i] -= (vp.linear_drag_N_s_m[i] + drag_quad_[i] * std::abs(v_B[i])) * v_B[i];
  w.force_W = x.q_WB * force_B;
  w.torque_B = torque;
  return w;
}

void Vehicle::substep(double h) {
  const MotorArray target = motors_.steady_thrusts(battery_.terminal_voltage_V());
  body_.step(h, [&](double s, const RigidBodyState& x) { return wrench_of(motors_.thrusts_after(s, target), x); });
  motors_.advance(h, target);
  t_ += h;
  const RigidBodyState& x = body_.state();
  const Wrench w = wrench_of(motors_.thrusts(), x);
  a_true_W_ = body_.acceleration_W(w);
  const Eigen::Vector3d c_B = x.q_WB.conjugate() * (w.force_W / config_.vehicle.mass_kg);
  imu_sample_ = imu_.measure(t_, c_B, x.w_B, rotor_frequency_hz(), h);
  imu_cz_sum_ += imu_sample_.specific_force_B.z();
  ++imu_count_;
  battery_.draw(motors_.electrical_power_W(config_.vehicle.air_density_kg_m3, config_.vehicle.disk_area_m2()), h);
}

void Vehicle::step_physics(double dt) {
  if (!(std::isfinite(dt) && dt > 0.0)) check::fail("Vehicle::step_physics dt", "must be finite and > 0", dt);
  const int n = static_cast<int>(std::ceil(dt / config_.physics_dt_s - 1e-9));
  const double h = dt / std::max(n, 1);
  for (int k = 0; k < std::max(n, 1); ++k) substep(h);
  estimate_fresh_ = false;
}

void Vehicle::sense() {
  if (estimate_fresh_) return;
  estimate_ = estimator_.estimate(body_.state());
  estimate_fresh_ = true;
}

void Vehicle::step_control(const ControlReference& reference, double t) {
  if (!std::isfinite(t) || (controlled_ && t < last_control_t_))
    check::fail("Vehicle::step_control t", "must be finite and not decrease", t);
  sense();
  adaptation_.update_voltage(battery_.terminal_voltage_V());
  if (controlled_ && imu_count_ > 0)
    adaptation_.update_km(model_thrust_mean_, imu_cz_sum_ / imu_count_, t - last_control_t_);
  last_control_ = controller_.compute(reference, estimate_, adaptation_.gain());
  motors_.set_commands(last_control_.motor_commands);
  collective_ = last_control_.collective_thrust_N;
  model_thrust_mean_ = collective_ / kMotorCount;
  imu_cz_sum_ = 0.0;
  imu_count_ = 0;
  controlled_ = true;
  last_control_t_ = t;
}

void Vehicle::command_motors(const MotorArray& u) {
  motors_.set_commands(u);
  const double K = adaptation_.gain();
  collective_ = 0.0;
  for (double ui : motors_.commands()) collective_ += std::max(0.0, config_.motor.curve.thrust(ui, K));
  model_thrust_mean_ = collective_ / kMotorCount;
  last_control_.motor_commands = motors_.commands();
  last_control_.collective_thrust_N = collective_;
}

Eigen::Vector3d Vehicle::acceleration(AccelerationSource source) const {
  AccelerationInputs in;
  in.imu_specific_force_B = imu_sample_.specific_force_B;
  in.q_WB_estimate = estimate_.q_WB;
  in.collective_thrust_N = collective_;
  in.mass_kg = config_.vehicle.mass_kg;
  in.gravity_W = config_.vehicle.gravity_W();
  in.true_acceleration_W = a_true_W_;
  return estimate_acceleration(source, in);
}

double Vehicle::rotor_frequency_hz() const {
  return motors_.mean_rotor_frequency_hz(config_.vehicle.air_density_kg_m3, config_.vehicle.prop_diameter_m);
}

}  // namespace rappids
