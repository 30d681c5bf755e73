#include "bench/sim/battery.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "scenes/check.hpp"
#include "scenes/fields.hpp"

namespace rappids {

void BatteryParams::validate() const {
  fields::validate(*this, "BatteryParams");
  using namespace check;
  if (ocv_soc.size() < 2) fail("BatteryParams.ocv_soc", "needs >= 2 points; size", static_cast<double>(ocv_soc.size()));
  if (ocv_volts.size() != ocv_soc.size())
    fail("BatteryParams.ocv_volts", "must have as many points as ocv_soc; size", static_cast<double>(ocv_volts.size()));
  if (ocv_soc.front() != 0.0) fail("BatteryParams.ocv_soc[0]", "must be 0", ocv_soc.front());
  if (ocv_soc.back() != 1.0) fail("BatteryParams.ocv_soc[last]", "must be 1", ocv_soc.back());
  for (std::size_t i = 0; i < ocv_soc.size(); ++i) {
    finite(indexed("BatteryParams.ocv_soc", i), ocv_soc[i]);
    positive(indexed("BatteryParams.ocv_volts", i), ocv_volts[i]);
    if (i > 0 && !(ocv_soc[i] > ocv_soc[i - 1]))
      fail(indexed("BatteryParams.ocv_soc", i), "must be strictly increasing", ocv_soc[i]);
    if (i > 0 && !(ocv_volts[i] >= ocv_volts[i - 1]))
      fail(indexed("BatteryParams.ocv_volts", i), "must be non-decreasing", ocv_volts[i]);
  }
}

double BatteryParams::open_circuit_voltage(double soc) const {
  const double s = std::clamp(soc, 0.0, 1.0);
  const auto it = std::upper_bound(ocv_soc.begin(), ocv_soc.end(), s);
  if (it == ocv_soc.end()) return ocv_volts.back();
  const std::size_t hi = static_cast<std::size_t>(it - ocv_soc.begin());
  const std::size_t lo = hi - 1;
  const double w = (s - ocv_soc[lo]) / (ocv_soc[hi] - ocv_soc[lo]);
  return ocv_volts[lo] + w * (ocv_volts[hi] - ocv_volts[lo]);
}

Battery::Battery(const BatteryParams& params) : params_(params) {
  params_.validate();
  soc_ = params_.initial_soc;
  voltage_ = params_.open_circuit_voltage(soc_);
  set_load(0.0);
}

double Battery::solve_current(double ocv, double power_W) {
  const double P = std::max(power_W, 0.0);
  const double R = params_.internal_resistance_ohm;
  overloaded_ = false;
  if (R <= 0.0) return P / ocv;
  const double disc = ocv * ocv - 4.0 * R * P;
  if (disc < 0.0) {
    overloaded_ = true;
    return ocv / (2.0 * R);
  }
  // Numerically stable form of the smaller root (ocv - sqrt(disc)) / (2R).
  return 2.0 * P / (ocv + std::sqrt(disc));
}

void Battery::set_load(double motor_power_W) {
  const double ocv = params_.open_circuit_voltage(soc_);
  current_ = solve_current(ocv, motor_power_W + params_.auxiliary_power_W);
  voltage_ = ocv - params_.internal_resistance_ohm * current_;
}

void Battery::draw(double motor_power_W, double dt) {
  const double ocv = params_.open_circuit_voltage(soc_);
  current_ = solve_current(ocv, motor_power_W + params_.auxiliary_power_W);
  soc_ = std::max(0.0, soc_ - current_ * dt / (3600.0 * params_.capacity_Ah));
  voltage_ = params_.open_circuit_voltage(soc_) - params_.internal_resistance_ohm * current_;
}

}  // namespace rappids
