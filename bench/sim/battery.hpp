#pragma once
// A 4S LiPo pack: open-circuit voltage (OCV) as a piecewise-linear function
// of state of charge (SoC), a series internal resistance and a capacity.
// The load is a power P (motors + avionics); the current solves
//   P = V_t I,  V_t = OCV(SoC) - R I   =>   I = (OCV - sqrt(OCV^2 - 4 R P)) / (2 R)
// (the smaller root; above the maximum power OCV^2 / (4 R) the current is
// clamped at OCV / (2 R) and `overloaded()` is set). SoC falls by I dt / C.
//
// Defaults: 16.8 V full, 14.0 V empty (table below, typical 4S discharge
// curve at low C-rate), R = 0.02 ohm, 5 Ah, 20 W avionics (Jetson + cameras).
// At hover (~360 W, ~23 A) the load sag is ~0.46 V and 5 Ah last ~12 min; a
// 60 s hover then sags only ~0.3 V. To show a clear sag in short tests
// lower `capacity_Ah` (e.g. 1 Ah: ~1.3 V of OCV drop in 60 s of hover).
#include <array>
#include <vector>

#include "scenes/fields.hpp"

namespace rappids {

struct BatteryParams {
  /// OCV table: SoC points (strictly increasing, 0 first, 1 last) [-] ...
  std::vector<double> ocv_soc{0.0, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
  /// ... and the pack voltage at each (non-decreasing) [V].
  std::vector<double> ocv_volts{14.0, 14.4, 14.7, 14.95, 15.1, 15.25, 15.4, 15.55, 15.75, 16.0, 16.35, 16.8};
  double internal_resistance_ohm = 0.02;  ///< series resistance of the pack [ohm]
  double capacity_Ah = 5.0;               ///< usable capacity [A h]
  double initial_soc = 1.0;               ///< SoC at the start [-]
  double auxiliary_power_W = 20.0;        ///< avionics load on top of the motors [W]

  /// What each scalar must be: the one list validate(), the suite parser
  /// (`episode.battery`) and run.json (`vehicle.battery_*`) use
  /// (scenes/fields.hpp). The OCV table is checked in validate().
  static constexpr auto field_table() {
    using B = BatteryParams;
    using namespace fields;
    return std::array{
        number("capacity_Ah", &B::capacity_Ah, positive(), "A h"),
        number("initial_soc", &B::initial_soc, open_closed(0, 1)),
        number("internal_resistance_ohm", &B::internal_resistance_ohm, non_negative(), "ohm"),
        number("auxiliary_power_W", &B::auxiliary_power_W, non_negative(), "W"),
    };
  }
  /// The table's requirements, then the OCV table's (sizes, 0 and 1 at the
  /// ends, increasing SoC, non-decreasing volts).
  void validate() const;
  /// Piecewise-linear OCV at a SoC (clamped to [0, 1]) [V].
  double open_circuit_voltage(double soc) const;
};

class Battery {
 public:
  explicit Battery(const BatteryParams& params);

  const BatteryParams& params() const { return params_; }
  double soc() const { return soc_; }
  double current_A() const { return current_; }
  double terminal_voltage_V() const { return voltage_; }
  double open_circuit_voltage_V() const { return params_.open_circuit_voltage(soc_); }
  bool overloaded() const { return overloaded_; }
  bool depleted() const { return soc_ <= 0.0; }

  /// Sets the load (motor power; auxiliary power is added) without
  /// discharging: updates current and terminal voltage.
  void set_load(double motor_power_W);
  /// Draws the load for dt: current from the load at the present SoC, then
  /// SoC -= I dt / C (floored at 0), then the terminal voltage at the new SoC.
  void draw(double motor_power_W, double dt);

 private:
  double solve_current(double ocv, double power_W);

  BatteryParams params_;
  double soc_;
  double current_ = 0.0;
  double voltage_;
  bool overloaded_ = false;
};

}  // namespace rappids
