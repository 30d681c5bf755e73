#include "planners/input_feasibility.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "scenes/check.hpp"

namespace rappids {

void InputLimits::validate() const {
  fields::validate(*this, "InputLimits");
  check::greater("InputLimits.f_max", f_max, f_min, "f_min");
}

const char* to_string(InputFeasibility r) {
  switch (r) {
    case InputFeasibility::kFeasible: return "feasible";
    case InputFeasibility::kThrustTooLow: return "thrust_too_low";
    case InputFeasibility::kThrustTooHigh: return "thrust_too_high";
    case InputFeasibility::kBodyRateTooHigh: return "body_rate_too_high";
    case InputFeasibility::kTiltTooHigh: return "tilt_too_high";
    case InputFeasibility::kIndeterminable: return "indeterminable";
  }
  return "unknown";
}

namespace {

// std::fmin / std::fmax with the values glibc's x86-64 versions return
// (minsd / maxsd: the first operand if strictly less / greater, else the
// second; a NaN operand is ignored), inline instead of a libm call.
inline double fmin_inline(double a, double b) {
  if (std::isnan(a)) return b;
  if (std::isnan(b)) return a;
  return a < b ? a : b;
}
inline double fmax_inline(double a, double b) {
  if (std::isnan(a)) return b;
  if (std::isnan(b)) return a;
  return a > b ? a : b;
}

/// The thrust vector s'' - g and the jerk per axis as power-basis
/// polynomials, plus the times where each axis' thrust component has an
/// interior extremum (roots of its jerk) and where its jerk has one.
class InputChecker {
 public:
  InputChecker(const Trajectory& traj, const Eigen::Vector3d& g, const InputLimits& lim)
      : T_(traj.duration()),
        fmin2_(lim.f_min * lim.f_min),
        fmax2_(lim.f_max * lim.f_max),
        wmax2_(lim.w_max * lim.w_max),
        min_section_(lim.min_section_time),
        tilt_checked_(lim.max_tilt < M_PI),
        cos_tilt_(std::cos(lim.max_tilt)) {
    for (int i = 0; i < 3; ++i) {
      const auto& c = traj.coeffs(i);
      f_[i] = {2.0 * c[2] - g[i], 6.0 * c[3], 12.0 * c[4], 20.0 * c[5]};
      j_[i] = {6.0 * c[3], 24.0 * c[4], 60.0 * c[5]};
      // Roots of j(t) = j0 + j1 t + j2 t^2 (stable formula; accuracy only
      // affects the bound to second order, and bounds are re-evaluated).
      const double j0 = j_[i][0], j1 = j_[i][1], j2 = j_[i][2];
      n_crit_[i] = 0;
      const double scale = std::fabs(j0) + std::fabs(j1) * T_ + std::fabs(j2) * T_ * T_;
      if (std::fabs(j2) * T_ * T_ > 1e-12 * scale) {
        const double disc = j1 * j1 - 4.0 * j2 * j0;
        if (disc >= 0.0) {
          const double q = -0.5 * (j1 + std::copysign(std::sqrt(disc), j1));
          if (q != 0.0) {
            add_crit(i, q / j2);
            add_crit(i, j0 / q);
          } else {
            add_crit(i, 0.0);
          }
        }
        j_vertex_[i] = -j1 / (2.0 * j2);
      } else {
        if (std::fabs(j1) * T_ > 1e-12 * scale) add_crit(i, -j0 / j1);
        j_vertex_[i] = -1.0;  // none
      }
    }
    // The vertical thrust component fv = up . (s'' - g), up = -g / |g|: a
    // cubic whose extrema are at the roots of up . s''' (a quadratic).
    const double g_norm = g.norm();
    const Eigen::Vector3d up = g_norm > 0.0 ? Eigen::Vector3d(-g / g_norm) : Eigen::Vector3d::UnitZ();
    double a[3];
    for (int k = 0; k < 4; ++k) fv_[k] = up.x() * f_[0][k] + up.y() * f_[1][k] + up.z() * f_[2][k];
    for (int k = 0; k < 3; ++k) a[k] = up.x() * j_[0][k] + up.y() * j_[1][k] + up.z() * j_[2][k];
    const double scale = std::fabs(a[0]) + std::fabs(a[1]) * T_ + std::fabs(a[2]) * T_ * T_;
    if (std::fabs(a[2]) * T_ * T_ > 1e-12 * scale) {
      const double disc = a[1] * a[1] - 4.0 * a[2] * a[0];
      if (disc >= 0.0) {
        const double q = -0.5 * (a[1] + std::copysign(std::sqrt(disc), a[1]));
        if (q != 0.0) {
          add_crit_v(q / a[2]);
          add_crit_v(a[0] / q);
        } else {
          add_crit_v(0.0);
        }
      }
    } else if (std::fabs(a[1]) * T_ > 1e-12 * scale) {
      add_crit_v(-a[0] / a[1]);
    }
  }

  int sections() const { return sections_; }

  InputFeasibility run() const {
    InputFeasibility r = check_point(0.0);
    if (r != InputFeasibility::kFeasible) return r;
    r = check_point(T_);
    if (r != InputFeasibility::kFeasible) return r;
    return check_section(0.0, T_);
  }

 private:
  void add_crit(int i, double t) {
    if (t > 0.0 && t < T_ && std::isfinite(t)) crit_[i][n_crit_[i]++] = t;
  }
  void add_crit_v(double t) {
    if (t > 0.0 && t < T_ && std::isfinite(t)) crit_v_[n_crit_v_++] = t;
  }
  /// Least vertical thrust component on [t1, t2] (exact).
  double vertical_min(double t1, double t2) const {
    double lo = fmin_inline(f_at(fv_, t1), f_at(fv_, t2));
    for (int k = 0; k < n_crit_v_; ++k)
      if (crit_v_[k] > t1 && crit_v_[k] < t2) lo = fmin_inline(lo, f_at(fv_, crit_v_[k]));
    return lo;
  }
  static double f_at(const std::array<double, 4>& f, double t) {
    return ((f[3] * t + f[2]) * t + f[1]) * t + f[0];
  }
  static double j_at(const std::array<double, 3>& j, double t) {
    return (j[2] * t + j[1]) * t + j[0];
  }

  /// Exact thrust and body rate |f x j| / |f|^2 at one time.
  InputFeasibility check_point(double t) const {
    double f[3], j[3];
    for (int i = 0; i < 3; ++i) {
      f[i] = f_at(f_[i], t);
      j[i] = j_at(j_[i], t);
    }
    const double f2 = f[0] * f[0] + f[1] * f[1] + f[2] * f[2];
    if (f2 > fmax2_) return InputFeasibility::kThrustTooHigh;
    if (f2 < fmin2_) return InputFeasibility::kThrustTooLow;
    const double cx = f[1] * j[2] - f[2] * j[1];
    const double cy = f[2] * j[0] - f[0] * j[2];
    const double cz = f[0] * j[1] - f[1] * j[0];
    if (f2 > 0.0 && cx * cx + cy * cy + cz * cz > wmax2_ * f2 * f2)
      return InputFeasibility::kBodyRateTooHigh;
    if (tilt_checked_ && f_at(fv_, t) < cos_tilt_ * std::sqrt(f2)) return InputFeasibility::kTiltTooHigh;
    return InputFeasibility::kFeasible;
  }

  InputFeasibility check_section(double t1, double t2) const {
    ++sections_;
    double fmin_sq = 0.0, fmax_sq = 0.0, jmax_sq = 0.0;
    for (int i = 0; i < 3; ++i) {
      double lo = f_at(f_[i], t1), hi = lo;
      const double v2 = f_at(f_[i], t2);
      lo = fmin_inline(lo, v2);
      hi = fmax_inline(hi, v2);
      for (int k = 0; k < n_crit_[i]; ++k) {
        const double tc = crit_[i][k];
        if (tc > t1 && tc < t2) {
          const double v = f_at(f_[i], tc);
          lo = fmin_inline(lo, v);
          hi = fmax_inline(hi, v);
        }
      }
      const double lo2 = lo * lo, hi2 = hi * hi;
      const double big = fmax_inline(lo2, hi2);
      // This component alone reaches beyond f_max (extrema are attained).
      if (big > fmax2_) return InputFeasibility::kThrustTooHigh;
      fmax_sq += big;
      if (lo > 0.0 || hi < 0.0) fmin_sq += fmin_inline(lo2, hi2);
      double jm = fmax_inline(std::fabs(j_at(j_[i], t1)), std::fabs(j_at(j_[i], t2)));
      const double tv = j_vertex_[i];
      if (tv > t1 && tv < t2) jm = fmax_inline(jm, std::fabs(j_at(j_[i], tv)));
      jmax_sq += jm * jm;
    }
    if (fmax_sq < fmin2_) return InputFeasibility::kThrustTooLow;   // whole section
    if (fmin_sq > fmax2_) return InputFeasibility::kThrustTooHigh;  // whole section
    const bool thrust_ok = fmin_sq >= fmin2_ && fmax_sq <= fmax2_;
    const bool rate_ok = fmin_sq > 0.0 && jmax_sq <= wmax2_ * fmin_sq;
    const bool tilt_ok = !tilt_checked_ || vertical_min(t1, t2) >= cos_tilt_ * std::sqrt(fmax_sq);
    if (thrust_ok && rate_ok && tilt_ok) return InputFeasibility::kFeasible;

    const double tm = 0.5 * (t1 + t2);
    if (tm - t1 < min_section_) return InputFeasibility::kIndeterminable;
    InputFeasibility r = check_point(tm);
    if (r != InputFeasibility::kFeasible) return r;
    r = check_section(t1, tm);
    if (r != InputFeasibility::kFeasible) return r;
    return check_section(tm, t2);
  }

  double T_;
  double fmin2_, fmax2_, wmax2_, min_section_;
  bool tilt_checked_;
  double cos_tilt_;
  std::array<double, 4> fv_{};  // up . (s'' - g), ascending powers
  double crit_v_[2] = {0.0, 0.0};
  int n_crit_v_ = 0;
  std::array<std::array<double, 4>, 3> f_;  // s'' - g per axis, ascending powers
  std::array<std::array<double, 3>, 3> j_;  // s''' per axis, ascending powers
  double crit_[3][2];
  int n_crit_[3];
  double j_vertex_[3];
  mutable int sections_ = 0;
};

}  // namespace

InputFeasibility check_input_feasibility(const Trajectory& traj, const Eigen::Vector3d& gravity,
                                         const InputLimits& limits) {
  return InputChecker(traj, gravity, limits).run();
}

InputFeasibilityWork check_input_feasibility_work(const Trajectory& traj, const Eigen::Vector3d& gravity,
                                                  const InputLimits& limits) {
  const InputChecker checker(traj, gravity, limits);
  InputFeasibilityWork w;
  w.result = checker.run();
  w.sections = checker.sections();
  return w;
}

}  // namespace rappids
