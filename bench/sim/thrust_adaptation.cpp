#include "bench/sim/thrust_adaptation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "scenes/check.hpp"

namespace rappids {

std::string to_string(ThrustAdaptationMode mode) {
  switch (mode) {
    case ThrustAdaptationMode::kOff: return "off";
    case ThrustAdaptationMode::kKv: return "kv";
    case ThrustAdaptationMode::kKvKm: return "kv+km";
  }
  return "?";
}

ThrustAdaptationMode thrust_adaptation_mode_from_string(const std::string& name) {
  for (auto m : {ThrustAdaptationMode::kOff, ThrustAdaptationMode::kKv, ThrustAdaptationMode::kKvKm})
    if (to_string(m) == name) return m;
  throw std::invalid_argument("unknown thrust adaptation mode '" + name + "'; valid: off, kv, kv+km");
}

void ThrustAdaptationConfig::validate() const {
  using namespace check;
  non_negative("ThrustAdaptationConfig.km_gain_per_s", km_gain_per_s);
  positive("ThrustAdaptationConfig.km_min", km_min);
  if (!(km_min <= 1.0)) fail("ThrustAdaptationConfig.km_min", "must be <= 1", km_min);
  if (!(std::isfinite(km_max) && km_max >= 1.0)) fail("ThrustAdaptationConfig.km_max", "must be finite and >= 1", km_max);
  positive("ThrustAdaptationConfig.fit_voltage_min_V", fit_voltage_min_V);
  if (!(std::isfinite(fit_voltage_max_V) && fit_voltage_max_V > fit_voltage_min_V))
    fail("ThrustAdaptationConfig.fit_voltage_max_V", "must be finite and > fit_voltage_min_V", fit_voltage_max_V);
  if (fit_points < 2) fail("ThrustAdaptationConfig.fit_points", "must be >= 2", fit_points);
}

double model_hover_command(const MotorParams& motor, double hover_thrust_per_motor_N, double voltage_V) {
  const double K = std::pow(voltage_V / motor.reference_voltage_V, motor.voltage_exponent);
  return motor.curve.command(hover_thrust_per_motor_N, K);
}

AffineFit fit_hover_command(const MotorParams& motor, double hover_thrust_per_motor_N, double v_min, double v_max,
                            int points) {
  if (points < 2 || !(v_max > v_min)) throw std::invalid_argument("fit_hover_command: need points >= 2 and v_max > v_min");
  double sv = 0.0, su = 0.0, svv = 0.0, svu = 0.0;
  for (int k = 0; k < points; ++k) {
    const double V = v_min + (v_max - v_min) * k / (points - 1);
    const double u = model_hover_command(motor, hover_thrust_per_motor_N, V);
    sv += V; su += u; svv += V * V; svu += V * u;
  }
  const double n = points;
  AffineFit fit;
  fit.slope = (n * svu - sv * su) / (n * svv - sv * sv);
  fit.offset = (su - fit.slope * sv) / n;
  return fit;
}

ThrustAdaptation::ThrustAdaptation(const ThrustAdaptationConfig& config, const MotorParams& motor, double mass_kg,
                                   double gravity_m_s2)
    : config_(config),
      mass_(mass_kg),
      hover_thrust_per_motor_(mass_kg * gravity_m_s2 / kMotorCount),
      reference_voltage_(motor.reference_voltage_V) {
  config_.validate();
  motor.validate();
  check::positive("ThrustAdaptation mass_kg", mass_kg);
  check::positive("ThrustAdaptation gravity_m_s2", gravity_m_s2);
  fit_ = fit_hover_command(motor, hover_thrust_per_motor_, config_.fit_voltage_min_V, config_.fit_voltage_max_V,
                           config_.fit_points);
  if (!(fit_(config_.fit_voltage_min_V) > 0.0 && fit_(config_.fit_voltage_max_V) > 0.0))
    throw std::invalid_argument("ThrustAdaptation: the hover-command fit is not positive over the fit range");
}

void ThrustAdaptation::update_voltage(double voltage_V) {
  if (config_.mode == ThrustAdaptationMode::kOff) return;
  const double h = fit_(voltage_V);
  k_V_ = h > 0.0 ? std::clamp(fit_(reference_voltage_) / h, 0.5, 2.0) : 2.0;
}

void ThrustAdaptation::update_km(double model_thrust_per_motor_N, double specific_force_z, double dt) {
  if (config_.mode != ThrustAdaptationMode::kKvKm || !(dt > 0.0)) return;
  const double f_hat = mass_ * specific_force_z / kMotorCount;
  const double err = (f_hat - model_thrust_per_motor_N) / hover_thrust_per_motor_;
  k_M_ = std::clamp(k_M_ + config_.km_gain_per_s * err * dt, config_.km_min, config_.km_max);
}

}  // namespace rappids
