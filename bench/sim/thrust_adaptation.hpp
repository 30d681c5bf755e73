#pragma once
// Thrust adaptation (the paper, Sec. III-E): the gain K = k_V k_M of the
// thrust model f_i(u_i) = K (c0 (u_i + c1)^2 + c2), used by the controller to
// invert desired thrusts into commands.
//
// k_V = h(V_R) / h(V), h the affine fit of the hover command against battery
// voltage. The paper fits h to flight data; here it is fitted offline (in
// the constructor) from the motor model: on `fit_points` voltages evenly
// spaced in [fit_voltage_min, fit_voltage_max] the hover command is
// u_h(V) = f^-1(m g / n; K = (V / V_ref)^voltage_exponent) (the nominal curve,
// without the unknown true_thrust_scale), and h(V) = a + b V is its least-
// squares line. V is the measured terminal voltage. Since u_h ~ 1/V - c1 is
// not affine and k_V is a ratio of commands rather than of gains, k_V alone
// under-compensates the sag (it recovers roughly half of it); k_M takes the
// rest. k_V is clamped to [0.5, 2].
//
// k_M = 1 + integral of gain (f_hat - f_model) / f_hover dt, with
// f_hat = m c_z / n (c_z the IMU's z specific force averaged over the last
// control period), f_model the mean thrust the model predicts for the last
// commands, f_hover = m g / n. The paper writes k_M = 1 + integral (f_i(u_i) -
// f_hat_i) dt with an implicit unit gain [1/(N s)]. We integrate the opposite
// difference: with K multiplying the model, K must grow when the measured
// thrust exceeds the prediction, otherwise the loop diverges. The error is
// normalised by f_hover so the gain is a rate: default 1.0 1/s (time constant
// ~1 s, slow against the ~0.4 s position loop, fast against the battery's
// minutes); k_M is clamped to [km_min, km_max] = [0.7, 1.3] (anti-windup when
// motors saturate or the IMU is wrong).
//
// Modes: off (K = 1 always), kv (K = k_V, k_M = 1), kv+km (K = k_V k_M).
#include <string>

#include "bench/sim/motor.hpp"

namespace rappids {

enum class ThrustAdaptationMode { kOff, kKv, kKvKm };

/// "off", "kv", "kv+km".
std::string to_string(ThrustAdaptationMode mode);
/// Inverse of to_string; throws std::invalid_argument listing the valid names.
ThrustAdaptationMode thrust_adaptation_mode_from_string(const std::string& name);

struct ThrustAdaptationConfig {
  ThrustAdaptationMode mode = ThrustAdaptationMode::kKvKm;
  double km_gain_per_s = 1.0;     ///< integral gain on the normalised thrust error [1/s]
  double km_min = 0.7;            ///< clamp of k_M [-]
  double km_max = 1.3;            ///< [-]
  double fit_voltage_min_V = 13.5;  ///< range of the offline hover-command fit [V]
  double fit_voltage_max_V = 16.8;
  int fit_points = 34;

  void validate() const;
};

/// h(V) = offset + slope V.
struct AffineFit {
  double offset = 0.0;  ///< [-]
  double slope = 0.0;   ///< [1/V]
  double operator()(double V) const { return offset + slope * V; }
};

/// The hover command u_h(V) of the nominal motor model at voltage V.
double model_hover_command(const MotorParams& motor, double hover_thrust_per_motor_N, double voltage_V);
/// Least-squares affine fit of model_hover_command over `points` voltages in [v_min, v_max].
AffineFit fit_hover_command(const MotorParams& motor, double hover_thrust_per_motor_N, double v_min, double v_max,
                            int points);

class ThrustAdaptation {
 public:
  ThrustAdaptation(const ThrustAdaptationConfig& config, const MotorParams& motor, double mass_kg,
                   double gravity_m_s2);

  /// k_V from the measured battery voltage (no-op when off).
  void update_voltage(double voltage_V);
  /// Integrates k_M over dt (only in kv+km): `model_thrust_per_motor_N` is
  /// the mean thrust the model predicted for the commands applied during dt,
  /// `specific_force_z` the IMU's mean c_z over dt [m/s^2].
  void update_km(double model_thrust_per_motor_N, double specific_force_z, double dt);

  double k_V() const { return k_V_; }
  double k_M() const { return k_M_; }
  /// The gain the controller uses: 1, k_V or k_V k_M by mode.
  double gain() const { return k_V_ * k_M_; }
  const AffineFit& hover_fit() const { return fit_; }
  const ThrustAdaptationConfig& config() const { return config_; }

 private:
  ThrustAdaptationConfig config_;
  double mass_;
  double hover_thrust_per_motor_;
  double reference_voltage_;
  AffineFit fit_;
  double k_V_ = 1.0;
  double k_M_ = 1.0;
};

}  // namespace rappids
