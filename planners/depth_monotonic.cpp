#include "planners/depth_monotonic.hpp"

#include <algorithm>
#include <cmath>

#include "planners/polynomial_roots.hpp"

namespace rappids {

int depth_monotonic_breaks(const Trajectory& traj_C, std::array<double, 6>& breaks) {
  const auto& c = traj_C.coeffs(2);
  const double T = traj_C.duration();
  // z'(t) = a4 t^4 + a3 t^3 + a2 t^2 + a1 t + a0
  const double a4 = 5.0 * c[5], a3 = 4.0 * c[4], a2 = 3.0 * c[3], a1 = 2.0 * c[2], a0 = c[1];
  double roots[4];
  int n;
  // The primitive comes to rest (v(T) = a(T) = 0), so z' has a double root
  // at T: divide (t - T)^2 out and solve the quadratic rest. The remainder
  // confirms the double root; otherwise solve the quartic.
  const double q2 = a4, q1 = a3 + 2.0 * T * q2, q0 = a2 + 2.0 * T * q1 - T * T * q2;
  const double r1 = a1 + 2.0 * T * q0 - T * T * q1, r0 = a0 - T * T * q0;
  const double scale = std::abs(a0) + std::abs(a1) * T + std::abs(a2) * T * T + std::abs(a3) * T * T * T +
                       std::abs(a4) * T * T * T * T;
  if (std::abs(r1) * T + std::abs(r0) <= 1e-10 * scale) {
    n = solve_quadratic(q2, q1, q0, roots);
  } else {
    n = solve_quartic(a4, a3, a2, a1, a0, roots);
  }
  int k = 0;
  breaks[k++] = 0.0;
  // Roots are sorted; skip those outside (0, T) or too close to a neighbour.
  const double eps = 1e-9 * std::max(1.0, T);
  for (int i = 0; i < n; ++i) {
    const double r = roots[i];
    if (r > breaks[k - 1] + eps && r < T - eps) breaks[k++] = r;
  }
  breaks[k++] = T;
  return k;
}

namespace {
// Coefficients a[0..4] (ascending) of p(t0 + h * x) from those of p(t).
inline void shift_scale(std::array<double, 5>& a, double t0, double h) {
  for (int i = 0; i < 4; ++i)
    for (int j = 3; j >= i; --j) a[j] += t0 * a[j + 1];
  double hk = h;
  for (int j = 1; j < 5; ++j) {
    a[j] *= hk;
    hk *= h;
  }
}
// Power basis on [0, 1] -> degree-4 Bernstein basis.
inline void to_bernstein(const std::array<double, 5>& p, std::array<double, 5>& b) {
  b[0] = p[0];
  b[1] = p[0] + p[1] / 4.0;
  b[2] = p[0] + p[1] / 2.0 + p[2] / 6.0;
  b[3] = p[0] + 0.75 * p[1] + 0.5 * p[2] + 0.25 * p[3];
  b[4] = p[0] + p[1] + p[2] + p[3] + p[4];
}
// de Casteljau split at x: left part into l, right part into r.
inline void split(const double* b, double x, double* l, double* r) {
  double w[5] = {b[0], b[1], b[2], b[3], b[4]};
  const double y = 1.0 - x;
  l[0] = w[0];
  r[4] = w[4];
  for (int k = 1; k < 5; ++k) {
    for (int i = 0; i < 5 - k; ++i) w[i] = y * w[i] + x * w[i + 1];
    l[k] = w[0];
    r[4 - k] = w[4 - k];
  }
}
inline bool all_positive(const double* b) {
  return b[0] > 0.0 && b[1] > 0.0 && b[2] > 0.0 && b[3] > 0.0 && b[4] > 0.0;
}
}  // namespace

SectionCurve SectionCurve::make(const Trajectory& traj_C, double t_from, double t_to) {
  SectionCurve s;
  s.t_from = t_from;
  s.t_to = t_to;
  for (int axis = 0; axis < 3; ++axis) {
    const auto& c = traj_C.coeffs(axis);
    std::array<double, 5> a{c[1], c[2], c[3], c[4], c[5]};
    shift_scale(a, t_from, t_to - t_from);
    to_bernstein(a, s.b[axis]);
  }
  return s;
}

void SectionCurve::keep_after(double lambda) {
  double l[5];
  for (auto& b : this->b) {
    double r[5];
    split(b.data(), lambda, l, r);
    std::copy(r, r + 5, b.begin());
  }
  t_from = time_at(lambda);
}

namespace {
// Certified prefix of one face function (Bernstein coefficients f, f[0] > 0)
// on [0, 1], searched no further than `limit`.
double face_prefix(const double* f, double limit, double min_len) {
  // Depth-first from lambda = 0: pieces are popped in order of position,
  // so [0, lo] is certified when a piece at lo is popped.
  struct Piece { double b[5]; double len; };
  Piece stack[64];
  int top = 0;
  stack[top] = Piece{{f[0], f[1], f[2], f[3], f[4]}, 1.0};
  ++top;
  double lo = 0.0;
  while (top > 0 && lo < limit) {
    const Piece p = stack[--top];
    if (all_positive(p.b)) {
      lo += p.len;
      continue;
    }
    if (!(p.b[0] > 0.0) || p.len <= min_len) break;
    // Bezier clipping. Every control point lies above the line from
    // (0, b0) with the steepest chord slope, and so does the curve
    // (Bernstein linear precision): the piece is inside up to where that
    // line reaches 0.
    double smax = 0.0;
    for (int i = 1; i < 5; ++i) smax = std::max(smax, (p.b[0] - p.b[i]) * (4.0 / i));
    const double step = p.b[0] / smax;  // smax > 0: some b_i <= 0 < b0
    if (step * p.len <= min_len) {  // the exit is within the resolution
      lo += step * p.len;
      break;
    }
    // If the piece ends outside, the curve stays below the line from
    // (1, b4) with the steepest chord rise and is outside beyond where that
    // line reaches 0: the first exit is in [step, hi].
    double hi = 1.0;
    if (p.b[4] < 0.0) {
      double rmax = 0.0;
      for (int i = 0; i < 4; ++i) rmax = std::max(rmax, (p.b[i] - p.b[4]) * (4.0 / (4 - i)));
      hi = std::max(step, 1.0 + p.b[4] / rmax);
    }
    Piece q;  // [step, hi] of p
    {
      double l[5], r[5];
      split(p.b, step, l, r);
      const double x = (hi - step) / (1.0 - step);
      if (x < 1.0) {
        split(r, x, q.b, l);
      } else {
        std::copy(r, r + 5, q.b);
      }
    }
    lo += step * p.len;
    q.len = (hi - step) * p.len;
    if (hi - step <= 0.5) {
      stack[top++] = q;
      continue;
    }
    // Clipping made little progress (several roots, or a loose hull): halve.
    Piece l, r;
    split(q.b, 0.5, l.b, r.b);
    l.len = r.len = 0.5 * q.len;
    stack[top++] = r;
    stack[top++] = l;
  }
  return lo;
}
}  // namespace

double certified_inside_prefix(const SectionCurve& curve,
                               const std::array<Eigen::Vector3d, 4>& normals, int max_depth) {
  const double min_len = std::ldexp(1.0, -std::min(max_depth, 60));
  double f[4][5];
  double bound[4];  // a first certified prefix (lower bound) per face
  int order[4], n = 0;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d& nk = normals[k];
    for (int i = 0; i < 5; ++i)
      f[k][i] = nk.x() * curve.b[0][i] + nk.y() * curve.b[1][i] + nk.z() * curve.b[2][i];
    if (all_positive(f[k])) continue;
    if (!(f[k][0] > 0.0)) return 0.0;
    double smax = 0.0;
    for (int i = 1; i < 5; ++i) smax = std::max(smax, (f[k][0] - f[k][i]) * (4.0 / i));
    bound[k] = f[k][0] / smax;
    order[n++] = k;
  }
  // Faces with the earliest possible exit first; a face whose bound is past
  // the exit found so far cannot change the result.
  // n <= 4, so std::sort only insertion-sorts. GCC 12 -O3 nevertheless warns
  // (-Warray-bounds) about `__first + 16` in libstdc++'s
  // __final_insertion_sort, a branch taken only for ranges longer than 16
  // elements: a false positive (it warns even for order + std::min(n, 4)).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Warray-bounds"
  std::sort(order, order + n, [&bound](int a, int b) { return bound[a] < bound[b]; });
#pragma GCC diagnostic pop
  double result = 1.0;
  for (int i = 0; i < n; ++i) {
    const int k = order[i];
    if (bound[k] >= result) break;
    result = std::min(result, face_prefix(f[k], result, min_len));
  }
  return result;
}

}  // namespace rappids
