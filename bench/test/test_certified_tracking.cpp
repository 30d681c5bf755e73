// Issue 10, item 2: tracking what the planner certifies input-feasible must
// never flip the vehicle or carry it out of the flight envelope.
//
// The flights that diverged in the paper suite (c1000/s5003/e0/paper at
// 6.425 s, rough/s900007/e0/paper at 8.537 s, rho0.02/s12/e0/rappids+thrust-
// adaptation at 1.075 s, ...) all ended the same way: the planner certified
// a trajectory whose thrust pointed 75-85 deg from the vertical (|s'' - g|
// above f_min = 5 m/s^2, but only 0.6-2.4 m/s^2 of it vertical); the
// controller clamped its desired attitude to the 0.6 rad tilt cone but kept
// the reference jerk's feedforward rate (5-6 rad/s of roll), which turned the
// vehicle on past the cone against the attitude P; at 60+ deg the collective
// projected on z_B fell to ~5 N, the mixer (collective first, f >= 0 per
// motor) kept 20 % of the roll torque, and the vehicle rolled over.
// The fixes: the planner's input check bounds the tilt (InputLimits::max_tilt
// = 0.5 rad), the controller drops the feedforward while a clamp is active.
//
// Here: chains of random trajectories, replanned at the camera rate from the
// vehicle's own estimate and acceleration source as the episode loop does,
// each the first of up to 60 random candidates the planner's check
// certifies (hops of 1.5-12 m ending at rest, steep dives, hard vertical
// brakes, reversals),
// tracked by the closed-loop vehicle with a goal-facing yaw; and the
// recorded trajectories of the diverged flights from their recorded states.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>

#include "bench/sim/vehicle.hpp"
#include "planners/input_feasibility.hpp"
#include "planners/planner.hpp"
#include "planners/trajectory.hpp"

namespace rappids {
namespace {

const Eigen::Vector3d kGravity(0.0, 0.0, -9.81);

/// The paper suite's vehicle: a 1 Ah battery from 60 % charge (sagging
/// to ~15 V), thrust adaptation and acceleration source per variant.
VehicleConfig paper_vehicle(ThrustAdaptationMode adaptation, AccelerationSource source) {
  VehicleConfig c;
  c.battery.capacity_Ah = 1.0;
  c.battery.initial_soc = 0.6;
  c.adaptation.mode = adaptation;
  c.acceleration_source = source;
  return c;
}

struct FlightStats {
  double max_tilt_rad = 0.0;     ///< of z_B from vertical
  double max_error_m = 0.0;      ///< |p - p_ref|
  double max_ref_accel = 0.0;    ///< largest |s''| tracked [m/s^2]
  double max_speed = 0.0;        ///< [m/s]
  double max_descent = 0.0;      ///< largest downward speed when a brake was certified [m/s]
  int certified = 0, brakes = 0;
  bool flipped = false;

  void merge(const FlightStats& o) {
    max_tilt_rad = std::max(max_tilt_rad, o.max_tilt_rad);
    max_error_m = std::max(max_error_m, o.max_error_m);
    max_ref_accel = std::max(max_ref_accel, o.max_ref_accel);
    max_speed = std::max(max_speed, o.max_speed);
    max_descent = std::max(max_descent, o.max_descent);
    certified += o.certified;
    brakes += o.brakes;
    flipped = flipped || o.flipped;
  }
};

double tilt_of(const RigidBodyState& x) {
  const Eigen::Vector3d z_B = x.q_WB.normalized() * Eigen::Vector3d::UnitZ();
  return std::acos(std::clamp(z_B.z(), -1.0, 1.0));
}

/// Tracks `traj` (started at t0) or holds its end; nullopt: hold `hold`.
ControlReference reference_at(const std::optional<Trajectory>& traj, double t0, const Eigen::Vector3d& hold,
                              double t) {
  ControlReference ref;
  if (!traj) {
    ref.p_W = hold;
    return ref;
  }
  const double tau = t - t0;
  if (tau < traj->duration()) {
    ref.p_W = traj->position(tau);
    ref.v_W = traj->velocity(tau);
    ref.a_W = traj->acceleration(tau);
    ref.j_W = traj->jerk(tau);
  } else {
    ref.p_W = traj->position(traj->duration());
  }
  return ref;
}

/// One chain of certified random trajectories, `duration` seconds long.
FlightStats fly_chain(std::uint64_t seed, const VehicleConfig& cfg, const InputLimits& limits, double duration) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const Eigen::Vector3d start(0.0, 0.0, 10.0), goal(30.0, 0.0, 10.0);
  RigidBodyState x0;
  x0.p_W = start;
  Vehicle v(cfg, seed, x0);
  FlightStats s;
  std::optional<Trajectory> traj;
  double t0 = 0.0;
  const double dt = cfg.control_dt_s;
  const auto steps = static_cast<long>(std::llround(duration / dt));
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (k % 3 == 0 && U(rng) < 0.3) {  // ~30 Hz frames, a new plan in 30 % of them
      const RigidBodyState& est = v.estimate();
      const Eigen::Vector3d p0 = est.p_W, v0 = est.v_W, a0 = v.planner_a0();
      const double heading = std::atan2(goal.y() - p0.y(), goal.x() - p0.x());
      for (int c = 0; c < 60; ++c) {
        const double T = 1.5 + 1.5 * U(rng);
        const double kind = U(rng);
        Eigen::Vector3d pT;
        bool brake = false;
        if (kind < 0.7) {  // a hop (long ones build up speed) or a steep dive
          const bool dive = kind < 0.2;
          const double az = heading + (U(rng) - 0.5) * 1.6;
          const double el = dive ? -0.8 - 0.5 * U(rng) : (U(rng) - 0.5) * 1.6;
          const double d = dive ? 6.0 + 6.0 * U(rng) : 1.5 + 10.5 * U(rng);
          pT = p0 + d * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
        } else if (kind < 0.85) {  // hard vertical brake: stop within a fraction of the free stopping distance
          pT = p0 + Eigen::Vector3d(v0.x() * T * U(rng), v0.y() * T * U(rng), v0.z() * T * 0.3 * U(rng));
          brake = true;
        } else {  // reversal
          pT = p0 - (1.0 + 3.0 * U(rng)) * Eigen::Vector3d(std::cos(heading), std::sin(heading), 0.4 * (U(rng) - 0.5));
        }
        const Trajectory cand(p0, v0, a0, pT, T);
        if (check_input_feasibility(cand, kGravity, limits) != InputFeasibility::kFeasible) continue;
        traj = cand;
        t0 = t;
        ++s.certified;
        if (brake) {
          ++s.brakes;
          s.max_descent = std::max(s.max_descent, -v0.z());
        }
        for (int i = 0; i <= 20; ++i) s.max_ref_accel = std::max(s.max_ref_accel, cand.acceleration(T * i / 20.0).norm());
        break;
      }
    }
    ControlReference ref = reference_at(traj, t0, start, t);
    const Eigen::Vector3d& pe = v.estimate().p_W;
    ref.yaw = std::hypot(goal.x() - pe.x(), goal.y() - pe.y()) > 0.5 ? std::atan2(goal.y() - pe.y(), goal.x() - pe.x())
                                                                       : 0.0;
    v.step_control(ref, t);
    for (int i = 0; i < 10; ++i) {
      v.step_physics(dt / 10.0);
      const RigidBodyState& x = v.truth();
      s.max_tilt_rad = std::max(s.max_tilt_rad, tilt_of(x));
      s.max_error_m = std::max(s.max_error_m, (x.p_W - ref.p_W).norm());
      s.max_speed = std::max(s.max_speed, x.v_W.norm());
      if ((x.q_WB.normalized() * Eigen::Vector3d::UnitZ()).z() < 0.0) s.flipped = true;
    }
    if (s.flipped) break;
  }
  return s;
}

FlightStats fly_chains(const VehicleConfig& cfg, const InputLimits& limits, int n, std::uint64_t first_seed) {
  FlightStats all;
  for (int i = 0; i < n; ++i) all.merge(fly_chain(first_seed + static_cast<std::uint64_t>(i), cfg, limits, 8.0));
  return all;
}

void print(const char* what, const FlightStats& s) {
  std::printf("%s: %d certified (%d brakes, max descent %.2f m/s), max |a_ref| %.1f m/s^2, max speed %.1f m/s, "
              "max tilt %.1f deg, max error %.3f m, flipped %d\n",
              what, s.certified, s.brakes, s.max_descent, s.max_ref_accel, s.max_speed, s.max_tilt_rad * 180.0 / M_PI,
              s.max_error_m, s.flipped ? 1 : 0);
}

// Bounds: the controller's own tilt clamp is 0.6 rad (34 deg); the vehicle
// stays within 45 deg and 0.5 m of the reference (measured: see the printed
// lines). The old check (no tilt limit) with the old controller flipped.
constexpr double kMaxTiltRad = 45.0 * M_PI / 180.0;
// The recorded trajectories ask for 56-86 deg; tracked anyway, the vehicle
// must stay upright (measured 37-47 deg).
constexpr double kMaxTiltUncertifiedRad = 60.0 * M_PI / 180.0;
constexpr double kMaxErrorM = 0.5;

void expect_tracked(const char* what, const FlightStats& s) {
  print(what, s);
  EXPECT_FALSE(s.flipped) << what;
  EXPECT_LT(s.max_tilt_rad, kMaxTiltRad) << what;
  EXPECT_LT(s.max_error_m, kMaxErrorM) << what;
  // The chains really were hard: many plans, hard brakes from real descents, speed.
  EXPECT_GT(s.certified, 1000) << what;
  EXPECT_GT(s.brakes, 100) << what;
  EXPECT_GT(s.max_descent, 2.0) << what;
  EXPECT_GT(s.max_speed, 4.0) << what;
}

TEST(CertifiedTracking, RandomChainsPaperVehicle) {
  // `paper`: kv+km adaptation, thrust-command acceleration.
  expect_tracked("paper vehicle",
                 fly_chains(paper_vehicle(ThrustAdaptationMode::kKvKm, AccelerationSource::kThrustCommand),
                            PlannerConfig{}.input_limits, 60, 1000));
}

TEST(CertifiedTracking, RandomChainsRappidsVehicle) {
  // `rappids`: no adaptation (a 12 % thrust deficit at 15 V), IMU acceleration.
  expect_tracked("rappids vehicle", fly_chains(paper_vehicle(ThrustAdaptationMode::kOff, AccelerationSource::kImu),
                                               PlannerConfig{}.input_limits, 60, 2000));
}

TEST(CertifiedTracking, RandomChainsRappidsVehicleThrustAdaptation) {
  expect_tracked("rappids+thrust-adaptation vehicle",
                 fly_chains(paper_vehicle(ThrustAdaptationMode::kKvKm, AccelerationSource::kImu),
                            PlannerConfig{}.input_limits, 60, 3000));
}

TEST(CertifiedTracking, HardestCertifiedVerticalBrakes) {
  // Falling straight down at 2-8 m/s, the shortest stop the check certifies
  // (T in 1.5-3 s, the sampler's range): its thrust reaches f_max-level
  // values the motors cannot give (24.4 m/s^2 at 16 V, 21.4 at 15 V), so
  // the collective saturates; the vehicle must still stay upright and brake.
  const InputLimits lim = PlannerConfig{}.input_limits;
  int flown = 0;
  for (const AccelerationSource src : {AccelerationSource::kThrustCommand, AccelerationSource::kImu}) {
    for (const ThrustAdaptationMode mode : {ThrustAdaptationMode::kKvKm, ThrustAdaptationMode::kOff}) {
      for (double speed = 2.0; speed <= 8.0; speed += 1.0) {
        for (double T = 1.5; T <= 3.0; T += 0.5) {
          const Eigen::Vector3d p0(0.0, 0.0, 20.0), v0(0.0, 0.0, -speed);
          std::optional<Trajectory> hardest;
          double peak = 0.0;
          for (double d = 0.05; d <= speed * T; d += 0.05) {  // shortest certified stop
            const Trajectory cand(p0, v0, Eigen::Vector3d::Zero(), p0 - Eigen::Vector3d(0.0, 0.0, d), T);
            if (check_input_feasibility(cand, kGravity, lim) != InputFeasibility::kFeasible) continue;
            hardest = cand;
            for (int i = 0; i <= 100; ++i) peak = std::max(peak, (cand.acceleration(T * i / 100.0) - kGravity).norm());
            break;
          }
          if (!hardest) continue;
          RigidBodyState x0;
          x0.p_W = p0;
          x0.v_W = v0;
          const VehicleConfig cfg = paper_vehicle(mode, src);
          Vehicle v(cfg, 17 + flown, x0);
          double max_tilt = 0.0, max_err = 0.0;
          for (long k = 0; k <= std::lround((T + 1.0) / cfg.control_dt_s); ++k) {
            const double t = k * cfg.control_dt_s;
            ControlReference ref = reference_at(hardest, 0.0, p0, t);
            ref.yaw = 0.3;
            v.step_control(ref, t);
            for (int i = 0; i < 10; ++i) {
              v.step_physics(cfg.control_dt_s / 10.0);
              max_tilt = std::max(max_tilt, tilt_of(v.truth()));
              max_err = std::max(max_err, (v.truth().p_W - ref.p_W).norm());
            }
          }
          ++flown;
          if (speed == 8.0 && T == 1.5)
            std::printf("brake from %.0f m/s in %.1f s (adaptation %s): peak thrust %.1f m/s^2, max tilt %.1f deg, "
                        "max error %.3f m\n",
                        speed, T, to_string(mode).c_str(), peak, max_tilt * 180.0 / M_PI, max_err);
          EXPECT_LT(max_tilt, kMaxTiltRad) << speed << " m/s, T " << T;
          EXPECT_LT(max_err, 2.0) << speed << " m/s, T " << T;
          EXPECT_LT(v.truth().v_W.norm(), 0.5) << speed << " m/s, T " << T;  // it did stop
        }
      }
    }
  }
  EXPECT_GT(flown, 80);
}

/// A trajectory switched to in a diverged flight, and the true state then
/// (logged at full precision from the flight on commit 622a728 / b27eb5e).
struct RecordedSwitch {
  const char* name;
  Eigen::Vector3d p0, v0, a0, pT;
  double T;
  Eigen::Vector3d p, v;
  Eigen::Quaterniond q;
  Eigen::Vector3d w;
};

std::vector<RecordedSwitch> recorded_switches() {
  return {
      {"c1000/s5003/e0/paper t=6.100",
       {15.583022825214844, 0.31483200237342973, 4.9392567567223464},
       {2.3917602574899801, -1.4172936092547195, 2.837411415642717},
       {-1.1659197582295171, 0.061022004169196765, -0.53942932283866973},
       {18.640451463075575, 1.6615033563616803, 4.0701409850208794},
       1.5296133723536216,
       {15.60016337760845, 0.3000436658824282, 4.9648747182905097},
       {2.3822237867249525, -1.4205883188010191, 2.845117347882955},
       {0.99752761992467376, -0.0027731980563513677, -0.065912349796240027, -0.024218154436168593},
       {-0.68019156250390156, -0.95320281375365701, 0.093103706884551857}},
      {"rough/s900007/e0/paper t=8.240",
       {22.127716193656333, 2.034389826224742, 3.2258039598148098},
       {1.870100795746273, 0.75707536453891222, 1.4715802039504562},
       {1.2438977290521747, -0.3395854948736286, -1.9834482595898839},
       {24.648879994412045, 1.0847326497382983, 1.8019671091115508},
       1.5289301616915054,
       {22.149072991259171, 2.0284060807028235, 3.2377678158838656},
       {1.8857413532498977, 0.76563154950641898, 1.4540974726922384},
       {0.99040629436372374, 0.02153141850566417, 0.083013048319135224, -0.10835406734689773},
       {1.7475079729092655, 0.52992026537588532, -0.13037140020583021}},
      {"rough/s900007/e0/paper t=8.270",
       {22.196567377426256, 2.0404084331614443, 3.2684068886465307},
       {1.9074843695414576, 0.75941788548894029, 1.4206417622505392},
       {1.2083130138973033, -0.71494757150312926, -2.741465415332613},
       {24.717152132667696, 0.47959346011697224, 1.2829092583738921},
       1.5086818167713165,
       {22.206238963890264, 2.0510685756335261, 3.2806205235410739},
       {1.92527362078978, 0.74255172249055001, 1.3994265281942659},
       {0.98766148641176221, 0.05652925153119457, 0.092949012891329189, -0.11264862619117501},
       {2.7382828638446641, 1.3088301028896687, -0.12244271811807733}},
  };
}

/// The largest tilt of the thrust s'' - g from the vertical on [0, T].
double max_thrust_tilt(const Trajectory& tr) {
  double m = 0.0;
  for (int i = 0; i <= 2000; ++i) {
    const Eigen::Vector3d f = tr.acceleration(tr.duration() * i / 2000.0) - kGravity;
    m = std::max(m, std::acos(std::clamp(f.z() / f.norm(), -1.0, 1.0)));
  }
  return m;
}

TEST(CertifiedTracking, RecordedDivergedTrajectoriesAreNoLongerCertified) {
  InputLimits no_tilt = PlannerConfig{}.input_limits;
  no_tilt.max_tilt = M_PI;
  for (const RecordedSwitch& r : recorded_switches()) {
    const Trajectory tr(r.p0, r.v0, r.a0, r.pT, r.T);
    std::printf("%s: max thrust tilt %.1f deg\n", r.name, max_thrust_tilt(tr) * 180.0 / M_PI);
    EXPECT_EQ(check_input_feasibility(tr, kGravity, no_tilt), InputFeasibility::kFeasible) << r.name;  // as before
    EXPECT_GT(max_thrust_tilt(tr), PlannerConfig{}.input_limits.max_tilt) << r.name;
    EXPECT_EQ(check_input_feasibility(tr, kGravity, PlannerConfig{}.input_limits), InputFeasibility::kTiltTooHigh)
        << r.name;
  }
}

TEST(CertifiedTracking, RecordedDivergedTrajectoriesDoNotFlipTheController) {
  // Even tracked (the old planner certified them), the controller now stays
  // upright: it clamps the tilt and drops the feedforward while clamped.
  for (const RecordedSwitch& r : recorded_switches()) {
    RigidBodyState x0;
    x0.p_W = r.p;
    x0.v_W = r.v;
    x0.q_WB = r.q.normalized();
    x0.w_B = r.w;
    const VehicleConfig cfg = paper_vehicle(ThrustAdaptationMode::kKvKm, AccelerationSource::kThrustCommand);
    Vehicle v(cfg, 7, x0);
    const Trajectory tr(r.p0, r.v0, r.a0, r.pT, r.T);
    double max_tilt = 0.0;
    bool flipped = false;
    for (long k = 0; k <= 300; ++k) {
      const double t = k * cfg.control_dt_s;
      ControlReference ref = reference_at(tr, 0.0, r.pT, t);
      ref.yaw = std::atan2(r.v.y(), r.v.x());
      v.step_control(ref, t);
      for (int i = 0; i < 10; ++i) {
        v.step_physics(cfg.control_dt_s / 10.0);
        max_tilt = std::max(max_tilt, tilt_of(v.truth()));
        flipped = flipped || (v.truth().q_WB.normalized() * Eigen::Vector3d::UnitZ()).z() < 0.0;
      }
    }
    std::printf("%s tracked: max tilt %.1f deg\n", r.name, max_tilt * 180.0 / M_PI);
    EXPECT_FALSE(flipped) << r.name;
    EXPECT_LT(max_tilt, kMaxTiltUncertifiedRad) << r.name;
  }
}

}  // namespace
}  // namespace rappids
