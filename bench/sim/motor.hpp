#pragma once
// The four motors with open-loop ESCs.
//
// Thrust model (the paper, Sec. III-E): per motor
//   f_i(u_i) = K (c0 (u_i + c1)^2 + c2),   u_i in [0, 1],
// c0, c1, c2 the nominal fit at the reference voltage V_ref (K = 1 there).
// With an open-loop ESC the rotor speed is about proportional to u V, so the
// thrust (~ speed^2) scales as (V / V_ref)^2; the simulated ("true") motors use
//   K_true(V) = true_thrust_scale * (V / V_ref)^voltage_exponent,
// voltage_exponent = 2 by default, true_thrust_scale = 1 (set it != 1 to give
// the controller an unmodelled thrust error that only k_M can remove).
// Defaults c0 = 13.3 N, c1 = 0.05, c2 = -0.0333 N (just below -c0 c1^2, so
// f(0) clamps to 0),
// V_ref = 16 V: f(1) = 14.63 N per motor, a thrust-to-weight ratio of 2.49
// for 2.4 kg; hover (5.886 N per motor) needs u = 0.617 at 16 V, 0.686 at 14.5 V.
//
// Dynamics: each motor's thrust follows its steady-state value with a
// first-order lag, f' = (f_ss(u, V) - f) / tau, tau = 30 ms (typical for a
// 9-inch prop on a 4S drive); u and V are held over a physics step and the
// lag is integrated exactly (exponential), so RK4 of the body sees the exact
// thrust at every stage.
//
// Derived quantities: rotor frequency from the static prop law f = C_T rho
// n^2 D^4 (n in rev/s, C_T = 0.1: hover at ~132 Hz with the defaults), used
// for the IMU's vibration; electrical power from momentum theory,
// P_i = f_i^1.5 / sqrt(2 rho A) / eta (A the disk area, eta the overall
// propulsion efficiency = figure of merit x motor x ESC, 0.5 by default:
// ~360 W, ~23 A at hover).
#include <array>

#include "bench/sim/vehicle_params.hpp"

namespace rappids {

/// f(u) = K (c0 (u + c1)^2 + c2).
struct ThrustCurve {
  double c0 = 13.3;   ///< [N]
  double c1 = 0.05;   ///< [-]
  double c2 = -0.0333; ///< [N]

  double thrust(double u, double K) const { return K * (c0 * (u + c1) * (u + c1) + c2); }
  /// Inverse of thrust(): the command giving thrust f with gain K, clamped to [0, 1].
  double command(double f, double K) const;
  /// Throws std::invalid_argument (fields prefixed by `prefix`).
  void validate(const char* prefix = "ThrustCurve") const;
};

struct MotorParams {
  ThrustCurve curve;                  ///< nominal fit at reference_voltage_V
  double reference_voltage_V = 16.0;  ///< V_ref, where K = 1 [V]
  double voltage_exponent = 2.0;      ///< K_true ~ (V / V_ref)^exponent [-]
  double true_thrust_scale = 1.0;     ///< actual / nominal thrust at V_ref [-]
  double time_constant_s = 0.03;      ///< first-order thrust lag [s]
  double torque_coefficient_m = 0.016;  ///< kappa: rotor drag torque per thrust [N m / N]
  double thrust_coefficient = 0.10;   ///< C_T in f = C_T rho n^2 D^4 [-]
  double propulsion_efficiency = 0.5; ///< ideal induced power / electrical power [-]

  void validate() const;
  /// The true motors' gain K_true(V) [-].
  double true_gain(double voltage_V) const;
};

class MotorSet {
 public:
  explicit MotorSet(const MotorParams& params);

  const MotorParams& params() const { return params_; }
  /// Commands, each clamped to [0, 1] (NaN -> 0).
  void set_commands(const MotorArray& u);
  const MotorArray& commands() const { return u_; }
  /// Overwrites the thrust state (initial conditions) [N].
  void set_thrusts(const MotorArray& f) { f_ = f; }
  const MotorArray& thrusts() const { return f_; }

  /// Steady-state thrusts of the current commands at voltage V [N] (>= 0).
  MotorArray steady_thrusts(double voltage_V) const;
  /// Thrusts h seconds after now, moving toward `target` with the lag.
  MotorArray thrusts_after(double h, const MotorArray& target) const;
  /// Advances the thrust state by dt toward `target` (exact).
  void advance(double dt, const MotorArray& target) { f_ = thrusts_after(dt, target); }

  /// Mean rotor frequency [Hz] for the given air density and prop diameter.
  double mean_rotor_frequency_hz(double air_density, double prop_diameter_m) const;
  /// Electrical power drawn by all motors [W].
  double electrical_power_W(double air_density, double disk_area_m2) const;

 private:
  MotorParams params_;
  MotorArray u_{};
  MotorArray f_{};
};

}  // namespace rappids
