#include "planners/polynomial_roots.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

// Method. Closed forms give first estimates (stable quadratic formula; cubic
// by the depressed cubic, Cardano for one real root, the trigonometric form
// for three; quartic by Ferrari's resolvent cubic). Closed forms lose
// accuracy on the small roots when the root magnitudes are spread (the
// depressed form is centred on the mean root), so the root of largest
// magnitude -- which they give accurately -- is deflated out with backward
// deflation (stable for the largest root) and the rest solved again at the
// lower degree. Every estimate then gets up to 3 Newton steps on the original
// polynomial (accepted only while |p| decreases). The real parts of complex
// pairs are kept as (double) roots when |p| there is at rounding-noise level,
// and neighbouring roots between which |p| stays at noise level are merged
// (so a double root is reported once even when rounding splits it).
namespace rappids {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
/// A leading coefficient at most this times the largest other one is dropped.
constexpr double kNegligibleLeading = 1e-10;
/// |p(x)| <= kNoise * eps * sum |c_k| |x|^k counts as zero (evaluation noise).
constexpr double kNoise = 64.0;
constexpr double kThird = 1.0 / 3.0;
constexpr double kHalfSqrt3 = 0.86602540378443864676;

/// Root estimates: `near` marks real parts of complex pairs (kept only if
/// the polynomial vanishes there to rounding noise).
struct Candidates {
  double x[4];
  bool near[4];
  int n = 0;
  void add(double v, bool is_near) {
    if (n < 4) {
      x[n] = v;
      near[n] = is_near;
      ++n;
    }
  }
};

struct Eval {
  double p;    // value
  double dp;   // derivative
  double abs;  // sum |c_k| |x|^k (scale of the rounding error of p)
};

/// c in descending powers, degree n.
inline Eval evaluate(const double* c, int n, double x) {
  double p = c[0];
  double dp = 0.0;
  double ab = std::fabs(c[0]);
  const double ax = std::fabs(x);
  for (int k = 1; k <= n; ++k) {
    dp = dp * x + p;
    p = p * x + c[k];
    ab = ab * ax + std::fabs(c[k]);
  }
  return {p, dp, ab};
}

inline bool at_noise_level(const Eval& e) { return std::fabs(e.p) <= kNoise * kEps * e.abs; }

/// Up to `steps` Newton steps on c, each accepted only if |p| decreases.
inline double polish(const double* c, int n, double x, int steps) {
  Eval e = evaluate(c, n, x);
  for (int it = 0; it < steps; ++it) {
    if (e.dp == 0.0 || at_noise_level(e)) break;  // nothing left to gain
    const double step = e.p / e.dp;
    const double xn = x - step;
    if (!std::isfinite(xn)) break;
    const Eval en = evaluate(c, n, xn);
    if (!(std::fabs(en.p) < std::fabs(e.p))) break;
    x = xn;
    e = en;
    if (std::fabs(step) <= 2.0 * kEps * std::fabs(x)) break;
  }
  return x;
}

/// Roots of the monic y^2 + b y + c: real (r1, r2) or the pair re +- i im.
struct QuadRoots {
  bool real;
  double r1, r2;  // real roots, or (re, im) of the pair
};

inline QuadRoots monic_quadratic(double b, double c) {
  const double h = -0.5 * b;
  const double d = h * h - c;
  if (d >= 0.0) {
    const double q = h + std::copysign(std::sqrt(d), h);  // no cancellation
    if (q == 0.0) return {true, 0.0, 0.0};                // b = c = 0
    return {true, q, c / q};
  }
  return {false, h, std::sqrt(-d)};
}

/// a x^2 + b x + c, a != 0.
inline void quadratic_candidates(double a, double b, double c, Candidates& out) {
  const double ia = 1.0 / a;
  const QuadRoots r = monic_quadratic(b * ia, c * ia);
  if (r.real) {
    out.add(r.r1, false);
    out.add(r.r2, false);
  } else {
    out.add(r.r1, true);
  }
}

/// c = {a, b, c, d} with a != 0.
void cubic_candidates(const double* c, Candidates& out) {
  const double ia = 1.0 / c[0];
  const double A = c[1] * ia;
  const double B = c[2] * ia;
  const double C = c[3] * ia;
  const double s = A * kThird;  // x = y - s
  const double p = B - A * s;
  const double q = C - s * (B - 2.0 * s * s);
  const double hq = 0.5 * q;
  const double tp = p * kThird;
  const double D = hq * hq + tp * tp * tp;

  double X;  // the real root to deflate (largest magnitude)
  if (D > 0.0) {
    // One real root (Cardano) and a complex pair.
    const double t = -hq - std::copysign(std::sqrt(D), hq);
    const double u = std::cbrt(t);  // |t| >= sqrt(D) > 0
    const double v = -tp / u;
    const double y1 = u + v;
    X = y1 - s;
    const double re = -0.5 * y1 - s;
    const double im = kHalfSqrt3 * std::fabs(u - v);
    if (X * X < re * re + im * im) {
      // The pair is larger: both estimates are as good as they get here.
      out.add(polish(c, 3, X, 2), false);
      out.add(re, true);
      return;
    }
  } else if (p == 0.0) {
    out.add(-s, false);  // triple root
    return;
  } else {
    // Three real roots (trigonometric form): m cos(theta + 2 pi k / 3).
    const double m = 2.0 * std::sqrt(-tp);
    const double arg = std::clamp(3.0 * q / (p * m), -1.0, 1.0);
    const double theta = std::acos(arg) * kThird;
    const double ct = m * std::cos(theta);
    const double st = m * std::sin(theta);
    const double x0 = ct - s;
    const double x1 = -0.5 * ct + kHalfSqrt3 * st - s;  // cos(theta - 2 pi / 3)
    const double x2 = -0.5 * ct - kHalfSqrt3 * st - s;  // cos(theta + 2 pi / 3)
    X = x0;
    if (std::fabs(x1) > std::fabs(X)) X = x1;
    if (std::fabs(x2) > std::fabs(X)) X = x2;
  }
  X = polish(c, 3, X, 2);
  if (X == 0.0) {  // the largest root is 0: all are
    out.add(0.0, false);
    return;
  }
  // Backward deflation by (x - X): stable for the largest root.
  const double iX = 1.0 / X;
  const double q0 = -c[3] * iX;
  const double q1 = (q0 - c[2]) * iX;
  const double q2 = (q1 - c[1]) * iX;
  out.add(X, false);
  if (q2 != 0.0 && std::isfinite(q2)) {
    quadratic_candidates(q2, q1, q0, out);
  } else {  // fall back to forward deflation
    const double f1 = c[1] + X * c[0];
    const double f0 = c[2] + X * f1;
    quadratic_candidates(c[0], f1, f0, out);
  }
}

/// Largest real root of the monic m^3 + b m^2 + c m + d.
double largest_real_root_monic_cubic(double b, double c, double d) {
  const double s = b * kThird;
  const double p = c - b * s;
  const double q = d - s * (c - 2.0 * s * s);
  const double hq = 0.5 * q;
  const double tp = p * kThird;
  const double D = hq * hq + tp * tp * tp;
  double x;
  if (D > 0.0) {
    const double u = std::cbrt(-hq - std::copysign(std::sqrt(D), hq));
    x = u - tp / u - s;
  } else if (p == 0.0) {
    x = -s;
  } else {
    const double m = 2.0 * std::sqrt(-tp);
    const double arg = std::clamp(3.0 * q / (p * m), -1.0, 1.0);
    x = m * std::cos(std::acos(arg) * kThird) - s;
  }
  const double coef[4] = {1.0, b, c, d};
  return polish(coef, 3, x, 3);
}

/// c = {a, b, c, d, e} with a != 0.
void quartic_candidates(const double* c, Candidates& out) {
  const double ia = 1.0 / c[0];
  const double A = c[1] * ia;
  const double B = c[2] * ia;
  const double C = c[3] * ia;
  const double D = c[4] * ia;
  const double s = 0.25 * A;  // x = y - s
  const double A2 = A * A;
  const double p = B - 0.375 * A2;
  const double q = C - 0.5 * A * B + 0.125 * A2 * A;
  const double r = D - 0.25 * A * C + 0.0625 * A2 * B - 0.01171875 * A2 * A2;

  // Four root estimates in y as two quadratic factors.
  QuadRoots f[2];
  double m = 0.0;
  if (q != 0.0) {
    // Ferrari: resolvent 8m^3 + 8p m^2 + (2p^2 - 8r) m - q^2 = 0, largest root > 0.
    m = largest_real_root_monic_cubic(p, 0.25 * p * p - r, -0.125 * q * q);
  }
  if (m > 0.0 && std::isfinite(m)) {
    const double w = std::sqrt(2.0 * m);
    const double k = 0.5 * q / w;
    f[0] = monic_quadratic(w, 0.5 * p + m - k);
    f[1] = monic_quadratic(-w, 0.5 * p + m + k);
  } else {
    // Biquadratic: z^2 + p z + r with z = y^2.
    const QuadRoots z = monic_quadratic(p, r);
    if (z.real) {
      for (int i = 0; i < 2; ++i) {
        const double zi = i == 0 ? z.r1 : z.r2;
        f[i] = monic_quadratic(0.0, -zi);  // y^2 - zi
      }
    } else {
      // y^4 + p y^2 + r = (y^2 + w y + t)(y^2 - w y + t), t = sqrt(r), w^2 = 2t - p.
      const double t = std::sqrt(r);
      const double w = std::sqrt(std::max(0.0, 2.0 * t - p));
      f[0] = monic_quadratic(w, t);
      f[1] = monic_quadratic(-w, t);
    }
  }

  // Pick the estimate of largest magnitude (in x) to deflate.
  int best = 0;
  double best_mag = -1.0;
  for (int i = 0; i < 2; ++i) {
    double mag;
    if (f[i].real) {
      mag = std::max(std::fabs(f[i].r1 - s), std::fabs(f[i].r2 - s));
    } else {
      const double re = f[i].r1 - s;
      mag = std::sqrt(re * re + f[i].r2 * f[i].r2);
    }
    if (mag > best_mag) {
      best_mag = mag;
      best = i;
    }
  }
  const QuadRoots& fb = f[best];
  if (fb.real) {
    double X = std::fabs(fb.r1 - s) >= std::fabs(fb.r2 - s) ? fb.r1 - s : fb.r2 - s;
    X = polish(c, 4, X, 2);
    if (X == 0.0) {  // the largest root is 0: all are
      out.add(0.0, false);
      return;
    }
    double d[4];
    const double iX = 1.0 / X;
    d[3] = -c[4] * iX;  // backward deflation by (x - X)
    d[2] = (d[3] - c[3]) * iX;
    d[1] = (d[2] - c[2]) * iX;
    d[0] = (d[1] - c[1]) * iX;
    if (!(d[0] != 0.0 && std::isfinite(d[0]))) {  // forward deflation instead
      d[0] = c[0];
      d[1] = c[1] + X * d[0];
      d[2] = c[2] + X * d[1];
      d[3] = c[3] + X * d[2];
    }
    out.add(X, false);
    cubic_candidates(d, out);
  } else {
    // Deflate the pair: x^2 + S x + P with S = -2 re, P = re^2 + im^2.
    const double re = fb.r1 - s;
    const double S = -2.0 * re;
    const double P = re * re + fb.r2 * fb.r2;
    out.add(re, true);
    const double iP = 1.0 / P;
    const double q0 = c[4] * iP;
    const double q1 = (c[3] - S * q0) * iP;
    const double q2 = (c[2] - S * q1 - q0) * iP;
    if (q2 != 0.0 && std::isfinite(q2)) {
      quadratic_candidates(q2, q1, q0, out);
    } else {  // forward deflation instead
      const double g1 = c[1] - S * c[0];
      const double g0 = c[2] - S * g1 - P * c[0];
      quadratic_candidates(c[0], g1, g0, out);
    }
  }
}

/// c in descending powers, degree n (1..4). Writes distinct sorted roots.
int solve(const double* c, int n, double* roots) {
  for (int k = 0; k <= n; ++k) {
    if (!std::isfinite(c[k])) return 0;
  }
  // Drop negligible leading coefficients.
  int lead = 0;
  while (lead < n) {
    double mx = 0.0;
    for (int k = lead + 1; k <= n; ++k) mx = std::max(mx, std::fabs(c[k]));
    if (std::fabs(c[lead]) > kNegligibleLeading * mx) break;
    ++lead;
  }
  const int m = n - lead;
  if (m == 0) return 0;  // a non-zero constant, or the zero polynomial
  const double* r = c + lead;

  Candidates cand;
  switch (m) {
    case 1: cand.add(-r[1] / r[0], false); break;
    case 2: quadratic_candidates(r[0], r[1], r[2], cand); break;
    case 3: cubic_candidates(r, cand); break;
    default: quartic_candidates(r, cand); break;
  }

  // Polish on the original polynomial; keep near-real estimates at noise level.
  double x[4];
  int cnt = 0;
  for (int i = 0; i < cand.n; ++i) {
    if (!std::isfinite(cand.x[i])) continue;
    const double xi = polish(c, n, cand.x[i], 3);
    if (cand.near[i] && !at_noise_level(evaluate(c, n, xi))) continue;
    x[cnt++] = xi;
  }
  for (int i = 1; i < cnt; ++i) {  // insertion sort (at most 4 values)
    const double v = x[i];
    int j = i;
    for (; j > 0 && x[j - 1] > v; --j) x[j] = x[j - 1];
    x[j] = v;
  }

  // Merge neighbours that are numerically one (multiple) root.
  int out = 0;
  for (int i = 0; i < cnt;) {
    int j = i;
    double sum = x[i];
    while (j + 1 < cnt) {
      const double a = x[j];
      const double b = x[j + 1];
      const bool same = (b - a) <= 4.0 * kEps * std::max(std::fabs(a), std::fabs(b)) ||
                        at_noise_level(evaluate(c, n, 0.5 * (a + b)));
      if (!same) break;
      ++j;
      sum += b;
    }
    roots[out++] = sum / static_cast<double>(j - i + 1);
    i = j + 1;
  }
  return out;
}

}  // namespace

int solve_quadratic(double a, double b, double c, double roots[2]) {
  const double coef[3] = {a, b, c};
  return solve(coef, 2, roots);
}

int solve_cubic(double a, double b, double c, double d, double roots[3]) {
  const double coef[4] = {a, b, c, d};
  return solve(coef, 3, roots);
}

int solve_quartic(double a, double b, double c, double d, double e, double roots[4]) {
  const double coef[5] = {a, b, c, d, e};
  return solve(coef, 4, roots);
}

}  // namespace rappids
