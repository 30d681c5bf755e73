#include "bench/sim/motor.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "scenes/check.hpp"

namespace rappids {

double ThrustCurve::command(double f, double K) const {
  const double s = (f / K - c2) / c0;
  if (!(s > 0.0)) return 0.0;
  const double u = std::sqrt(s) - c1;
  return std::clamp(u, 0.0, 1.0);
}

void ThrustCurve::validate(const char* prefix) const {
  using namespace check;
  const std::string p(prefix);
  positive(p + ".c0", c0);
  finite(p + ".c1", c1);
  finite(p + ".c2", c2);
  // The curve must be increasing on [0, 1] (so it can be inverted) and give
  // positive thrust at full command.
  if (!(c1 >= 0.0)) fail(p + ".c1", "must be >= 0 (thrust increasing on [0, 1])", c1);
  if (!(thrust(1.0, 1.0) > 0.0)) fail(p + ".c2", "gives non-positive thrust at u = 1", c2);
}

void MotorParams::validate() const {
  using namespace check;
  curve.validate("MotorParams.curve");
  positive("MotorParams.reference_voltage_V", reference_voltage_V);
  in_range("MotorParams.voltage_exponent", voltage_exponent, 0.0, 4.0);
  positive("MotorParams.true_thrust_scale", true_thrust_scale);
  positive("MotorParams.time_constant_s", time_constant_s);
  non_negative("MotorParams.torque_coefficient_m", torque_coefficient_m);
  positive("MotorParams.thrust_coefficient", thrust_coefficient);
  in_range("MotorParams.propulsion_efficiency", propulsion_efficiency, 1e-3, 1.0);
}

double MotorParams::true_gain(double voltage_V) const {
  const double r = std::max(voltage_V, 0.0) / reference_voltage_V;
  return true_thrust_scale * std::pow(r, voltage_exponent);
}

MotorSet::MotorSet(const MotorParams& params) : params_(params) { params_.validate(); }

void MotorSet::set_commands(const MotorArray& u) {
  for (int i = 0; i < kMotorCount; ++i) u_[i] = std::isnan(u[i]) ? 0.0 : std::clamp(u[i], 0.0, 1.0);
}

MotorArray MotorSet::steady_thrusts(double voltage_V) const {
  const double K = params_.true_gain(voltage_V);
  MotorArray f{};
  for (int i = 0; i < kMotorCount; ++i) f[i] = std::max(0.0, params_.curve.thrust(u_[i], K));
  return f;
}

MotorArray MotorSet::thrusts_after(double h, const MotorArray& target) const {
  const double decay = std::exp(-h / params_.time_constant_s);
  MotorArray f{};
  for (int i = 0; i < kMotorCount; ++i) f[i] = target[i] + (f_[i] - target[i]) * decay;
  return f;
}

double MotorSet::mean_rotor_frequency_hz(double air_density, double prop_diameter_m) const {
  const double d2 = prop_diameter_m * prop_diameter_m;
  const double denom = params_.thrust_coefficient * air_density * d2 * d2;
  if (!(denom > 0.0)) return 0.0;
  double sum = 0.0;
  for (double f : f_) sum += std::sqrt(std::max(f, 0.0) / denom);
  return sum / kMotorCount;
}

double MotorSet::electrical_power_W(double air_density, double disk_area_m2) const {
  const double denom = std::sqrt(2.0 * air_density * disk_area_m2);
  if (!(denom > 0.0)) return 0.0;
  double p = 0.0;
  for (double f : f_) {
    const double fp = std::max(f, 0.0);
    p += fp * std::sqrt(fp);
  }
  return p / denom / params_.propulsion_efficiency;
}

}  // namespace rappids
