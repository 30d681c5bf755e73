#pragma once
// The simulated vehicle: rigid body + motors + battery + IMU + state
// estimator + controller + thrust adaptation, stepped by the episode runner:
//   sense()  draws the state estimate of the current physics state (once:
//       again only after the physics moved); step_control senses first;
//   step_control(reference, t)  at the control rate (100 Hz): sense, update k_V (battery voltage) and k_M (IMU thrust estimate
//       over the last control period), run the controller, set the motors;
//   step_physics(dt)  at the physics rate: split into substeps of at most
//       physics_dt_s (1 ms); per substep the motor lag is integrated exactly
//       (commands and battery voltage held), the body with RK4, then the IMU
//       is sampled and the battery drains by the motors' power.
// The motors see the battery voltage of the previous substep (a 1 ms lag
// that breaks the algebraic loop voltage -> thrust -> current -> voltage).
// It knows nothing of forests or of the planner.
#include <cstdint>

#include <Eigen/Core>

#include "bench/sim/acceleration_source.hpp"
#include "bench/sim/battery.hpp"
#include "bench/sim/controller.hpp"
#include "bench/sim/imu.hpp"
#include "bench/sim/motor.hpp"
#include "bench/sim/rigid_body.hpp"
#include "bench/sim/state_estimator.hpp"
#include "bench/sim/thrust_adaptation.hpp"
#include "bench/sim/vehicle_params.hpp"

namespace rappids {

struct VehicleConfig {
  VehicleParams vehicle;
  MotorParams motor;
  BatteryParams battery;
  ImuParams imu;
  StateEstimatorNoise estimator;
  ControllerGains controller;
  ThrustAdaptationConfig adaptation;
  AccelerationSource acceleration_source = AccelerationSource::kThrustCommand;  ///< for planner_a0()
  double physics_dt_s = 0.001;  ///< largest physics substep, in (0, 1 ms] [s]
  double control_dt_s = 0.01;   ///< nominal control period (100 Hz) [s]

  /// Validates every part; throws std::invalid_argument naming the field.
  void validate() const;
};

/// Initial motor state: spinning at hover thrust (commands giving hover at
/// the initial voltage) or stopped.
enum class MotorStart { kHover, kOff };

class Vehicle {
 public:
  /// `seed` drives the IMU (derive_seed({seed, kImuNoise})) and the state
  /// estimator (derive_seed({seed, kStateNoise})). The initial estimate is the
  /// initial truth (no noise drawn until the first step_control).
  Vehicle(const VehicleConfig& config, std::uint64_t seed, const RigidBodyState& initial,
          MotorStart start = MotorStart::kHover);

  /// One control update for the reference sampled at time t [s] (t must not
  /// decrease; the k_M integral uses the time since the previous call).
  void step_control(const ControlReference& reference, double t);
  /// Draws the state estimate of the current physics state, unless one was
  /// drawn since the physics last moved (so the planner and the controller
  /// of one instant see the same estimate).
  void sense();
  /// Open-loop motor commands, bypassing the controller (tests, debugging);
  /// the collective command becomes the model's thrust for them.
  void command_motors(const MotorArray& u);
  /// Advances the physics by dt > 0 [s].
  void step_physics(double dt);

  double time() const { return t_; }                          ///< physics time [s]
  const RigidBodyState& truth() const { return body_.state(); }
  const RigidBodyState& estimate() const { return estimate_; }  ///< at the last sense()
  const ImuSample& imu() const { return imu_sample_; }          ///< latest raw sample
  const Imu& imu_sensor() const { return imu_; }
  const Battery& battery() const { return battery_; }
  double battery_voltage() const { return battery_.terminal_voltage_V(); }
  double k_V() const { return adaptation_.k_V(); }
  double k_M() const { return adaptation_.k_M(); }
  double thrust_gain() const { return adaptation_.gain(); }     ///< K = k_V k_M used by the controller
  const ThrustAdaptation& adaptation() const { return adaptation_; }
  /// The last collective thrust command c [N].
  double collective_thrust_command() const { return collective_; }
  /// The planner's initial acceleration per config().acceleration_source [m/s^2].
  Eigen::Vector3d planner_a0() const { return acceleration(config_.acceleration_source); }
  /// The initial acceleration per any source [m/s^2].
  Eigen::Vector3d acceleration(AccelerationSource source) const;
  /// True acceleration of the CoM at the end of the last substep [m/s^2].
  const Eigen::Vector3d& true_acceleration_W() const { return a_true_W_; }
  const MotorArray& motor_thrusts() const { return motors_.thrusts(); }
  const MotorArray& motor_commands() const { return motors_.commands(); }
  double rotor_frequency_hz() const;
  const ControlOutput& last_control() const { return last_control_; }
  const VehicleConfig& config() const { return config_; }
  const Controller& controller() const { return controller_; }

 private:
  Wrench wrench_of(const MotorArray& f, const RigidBodyState& x) const;
  void substep(double h);

  VehicleConfig config_;
  std::array<MotorMount, kMotorCount> layout_;
  Eigen::Vector3d drag_quad_;
  RigidBody body_;
  MotorSet motors_;
  Battery battery_;
  Imu imu_;
  StateEstimator estimator_;
  Controller controller_;
  ThrustAdaptation adaptation_;

  double t_ = 0.0;
  RigidBodyState estimate_;
  ImuSample imu_sample_;
  Eigen::Vector3d a_true_W_ = Eigen::Vector3d::Zero();
  ControlOutput last_control_;
  double collective_ = 0.0;
  double model_thrust_mean_ = 0.0;  ///< per motor, of the commands applied now [N]
  double imu_cz_sum_ = 0.0;         ///< sum of c_z since the last control
  int imu_count_ = 0;
  bool controlled_ = false;         ///< step_control has run
  bool estimate_fresh_ = false;     ///< estimate_ was drawn at the current physics state
  double last_control_t_ = 0.0;
};

}  // namespace rappids
