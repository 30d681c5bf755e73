// Real-root solvers against polynomials built from known roots and against
// companion-matrix eigenvalues (Eigen) of random polynomials.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <iostream>
#include <vector>

#include "planners/polynomial_roots.hpp"
#include "scenes/random.hpp"

namespace rappids {
namespace {

using Coeffs = std::vector<double>;  // descending powers

/// lead * prod (x - r_i) * prod (x^2 - 2 re x + re^2 + im^2), descending.
Coeffs from_roots(double lead, const std::vector<double>& real,
                  const std::vector<std::complex<double>>& pairs = {}) {
  Coeffs c{lead};
  auto mul = [&c](const Coeffs& f) {
    Coeffs r(c.size() + f.size() - 1, 0.0);
    for (size_t i = 0; i < c.size(); ++i)
      for (size_t j = 0; j < f.size(); ++j) r[i + j] += c[i] * f[j];
    c = r;
  };
  for (double x : real) mul({1.0, -x});
  for (auto z : pairs) mul({1.0, -2.0 * z.real(), std::norm(z)});
  return c;
}

/// Dispatches on the degree (size - 1).
std::vector<double> solve(const Coeffs& c) {
  double r[4];
  int n = 0;
  switch (c.size()) {
    case 3: n = solve_quadratic(c[0], c[1], c[2], r); break;
    case 4: n = solve_cubic(c[0], c[1], c[2], c[3], r); break;
    case 5: n = solve_quartic(c[0], c[1], c[2], c[3], c[4], r); break;
    default: ADD_FAILURE() << "bad degree"; break;
  }
  EXPECT_GE(n, 0);
  EXPECT_LE(n, static_cast<int>(c.size()) - 1);
  std::vector<double> out(r, r + n);
  for (size_t i = 1; i < out.size(); ++i) EXPECT_LT(out[i - 1], out[i]) << "not sorted/distinct";
  return out;
}

std::vector<double> distinct_sorted(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

/// Expects `got` to match `want` (distinct, any order) within tol * max(1, |r|).
void expect_roots(const std::vector<double>& got, std::vector<double> want, double tol,
                  const Coeffs& c) {
  want = distinct_sorted(want);
  ASSERT_EQ(got.size(), want.size()) << "coefficients: " << ::testing::PrintToString(c)
                                     << " got " << ::testing::PrintToString(got) << " want "
                                     << ::testing::PrintToString(want);
  for (size_t i = 0; i < want.size(); ++i) {
    EXPECT_NEAR(got[i], want[i], tol * std::max(1.0, std::fabs(want[i])))
        << "root " << i << " of " << ::testing::PrintToString(c);
  }
}

/// Draws n roots in [-lo_hi, lo_hi] with pairwise separation >= sep.
std::vector<double> separated_roots(Rng& rng, int n, double range, double sep) {
  for (;;) {
    std::vector<double> r;
    for (int i = 0; i < n; ++i) r.push_back(rng.uniform(-range, range));
    std::sort(r.begin(), r.end());
    bool ok = true;
    for (int i = 1; i < n; ++i) ok = ok && (r[i] - r[i - 1] >= sep);
    if (ok) return r;
  }
}

double random_lead(Rng& rng) {
  const double mag = std::pow(10.0, rng.uniform(-2.0, 2.0));
  return rng.uniform() < 0.5 ? -mag : mag;
}

TEST(PolynomialRoots, RandomSimpleRoots) {
  Rng rng(1);
  for (int deg = 2; deg <= 4; ++deg) {
    for (int trial = 0; trial < 20000; ++trial) {
      const auto roots = separated_roots(rng, deg, 10.0, 0.05);
      const Coeffs c = from_roots(random_lead(rng), roots);
      expect_roots(solve(c), roots, 1e-8, c);
      if (HasFailure()) return;
    }
  }
}

TEST(PolynomialRoots, ComplexPairsAreNotReported) {
  Rng rng(2);
  for (int trial = 0; trial < 20000; ++trial) {
    const std::complex<double> z(rng.uniform(-5, 5), rng.uniform(0.05, 5));
    const std::complex<double> w(rng.uniform(-5, 5), rng.uniform(0.05, 5));
    const double lead = random_lead(rng);
    // quadratic: the pair only
    Coeffs c = from_roots(lead, {}, {z});
    expect_roots(solve(c), {}, 0.0, c);
    // cubic: one real root + pair
    const double r = rng.uniform(-5, 5);
    c = from_roots(lead, {r}, {z});
    expect_roots(solve(c), {r}, 1e-9, c);
    // quartic: two real + pair, and two pairs
    const auto rr = separated_roots(rng, 2, 5.0, 0.05);
    c = from_roots(lead, rr, {z});
    expect_roots(solve(c), rr, 1e-8, c);
    c = from_roots(lead, {}, {z, w});
    expect_roots(solve(c), {}, 0.0, c);
    if (HasFailure()) return;
  }
}

TEST(PolynomialRoots, DoubleRootsReportedOnce) {
  Rng rng(3);
  for (int trial = 0; trial < 20000; ++trial) {
    const auto r = separated_roots(rng, 3, 5.0, 0.1);
    const double lead = random_lead(rng);
    Coeffs c = from_roots(lead, {r[0], r[0]});
    expect_roots(solve(c), {r[0]}, 1e-6, c);
    c = from_roots(lead, {r[0], r[0], r[1]});
    expect_roots(solve(c), {r[0], r[1]}, 1e-6, c);
    c = from_roots(lead, {r[0], r[0], r[1], r[2]});
    expect_roots(solve(c), {r[0], r[1], r[2]}, 1e-6, c);
    c = from_roots(lead, {r[0], r[0], r[1], r[1]});
    expect_roots(solve(c), {r[0], r[1]}, 1e-6, c);
    c = from_roots(lead, {r[0], r[0]}, {{r[1], 0.5}});
    expect_roots(solve(c), {r[0]}, 1e-6, c);
    if (HasFailure()) return;
  }
}

TEST(PolynomialRoots, TripleAndQuadrupleRoots) {
  Rng rng(4);
  for (int trial = 0; trial < 20000; ++trial) {
    const auto r = separated_roots(rng, 2, 5.0, 0.2);
    const double lead = random_lead(rng);
    Coeffs c = from_roots(lead, {r[0], r[0], r[0]});
    expect_roots(solve(c), {r[0]}, 1e-4, c);
    c = from_roots(lead, {r[0], r[0], r[0], r[1]});
    expect_roots(solve(c), {r[0], r[1]}, 1e-4, c);
    c = from_roots(lead, {r[0], r[0], r[0], r[0]});
    expect_roots(solve(c), {r[0]}, 1e-3, c);
    if (HasFailure()) return;
  }
  // Exactly representable multiple roots at 0 and small integers.
  expect_roots(solve({1, 0, 0, 0}), {0.0}, 0.0, {1, 0, 0, 0});
  expect_roots(solve({2, 0, 0, 0, 0}), {0.0}, 0.0, {2, 0, 0, 0, 0});
  expect_roots(solve(from_roots(1, {0, 0, 1, -2})), {-2, 0, 1}, 1e-12, from_roots(1, {0, 0, 1, -2}));
  expect_roots(solve(from_roots(1, {1, 1, 1})), {1}, 1e-12, from_roots(1, {1, 1, 1}));
}

TEST(PolynomialRoots, ClusteredRootsStayDistinct) {
  Rng rng(5);
  for (int trial = 0; trial < 20000; ++trial) {
    const double r = rng.uniform(-5, 5);
    const double h = std::pow(10.0, rng.uniform(-3.0, -2.0));
    const double lead = random_lead(rng);
    Coeffs c = from_roots(lead, {r, r + h});
    expect_roots(solve(c), {r, r + h}, 1e-9, c);
    c = from_roots(lead, {r, r + h, r + 2 * h});
    expect_roots(solve(c), {r, r + h, r + 2 * h}, 1e-7, c);
    if (HasFailure()) return;
  }
}

TEST(PolynomialRoots, ClusteredRootsValues) {
  Rng rng(6);
  for (int trial = 0; trial < 20000; ++trial) {
    const double r = rng.uniform(-5, 5);
    const double h = std::pow(10.0, rng.uniform(-3.0, -2.0));
    const double s = rng.uniform(6, 9);
    const Coeffs c = from_roots(random_lead(rng), {r, r + h, r + 2 * h, s});
    expect_roots(solve(c), {r, r + h, r + 2 * h, s}, 1e-7, c);
    if (HasFailure()) return;
  }
}

TEST(PolynomialRoots, NegligibleLeadingCoefficientDegrades) {
  Rng rng(7);
  for (int deg = 2; deg <= 4; ++deg) {
    for (int trial = 0; trial < 5000; ++trial) {
      const auto roots = separated_roots(rng, deg - 1, 5.0, 0.05);
      const double lead = random_lead(rng);
      // (eps x - 1) * q(x): leading coefficient eps relative, one root at 1/eps.
      for (double eps : {1e-12, 1e-14, 0.0}) {
        const Coeffs q = from_roots(lead, roots);
        Coeffs c(q.size() + 1, 0.0);
        for (size_t i = 0; i < q.size(); ++i) {
          c[i] += eps * q[i];
          c[i + 1] -= q[i];
        }
        expect_roots(solve(c), roots, 1e-8, c);
      }
      if (HasFailure()) return;
    }
  }
}

TEST(PolynomialRoots, SmallButSignificantLeadingCoefficientKeepsAllRoots) {
  Rng rng(8);
  for (int deg = 2; deg <= 4; ++deg) {
    for (int trial = 0; trial < 5000; ++trial) {
      const auto small = separated_roots(rng, deg - 1, 5.0, 0.05);
      for (double big : {1e3, -1e5, 1e6, -1e7}) {
        std::vector<double> roots = small;
        roots.push_back(big);
        const Coeffs c = from_roots(random_lead(rng), roots);
        expect_roots(solve(c), roots, 1e-8, c);
      }
      if (HasFailure()) return;
    }
  }
  // Two large roots, and a large complex pair, over small ones (quartic).
  for (int trial = 0; trial < 5000; ++trial) {
    const auto small = separated_roots(rng, 2, 5.0, 0.05);
    Coeffs c = from_roots(random_lead(rng), {small[0], small[1], 1e3, -3e3});
    expect_roots(solve(c), {small[0], small[1], 1e3, -3e3}, 1e-8, c);
    c = from_roots(random_lead(rng), small, {{1e3, 2e2}});
    expect_roots(solve(c), small, 1e-8, c);
    if (HasFailure()) return;
  }
}

TEST(PolynomialRoots, DegenerateInputs) {
  double r[4];
  EXPECT_EQ(solve_quadratic(0, 0, 0, r), 0);
  EXPECT_EQ(solve_quadratic(0, 0, 3, r), 0);
  ASSERT_EQ(solve_quadratic(0, 2, -3, r), 1);
  EXPECT_DOUBLE_EQ(r[0], 1.5);
  ASSERT_EQ(solve_cubic(0, 1, -3, 2, r), 2);
  EXPECT_NEAR(r[0], 1.0, 1e-14);
  EXPECT_NEAR(r[1], 2.0, 1e-14);
  ASSERT_EQ(solve_quartic(0, 0, 0, 4, -2, r), 1);
  EXPECT_DOUBLE_EQ(r[0], 0.5);
  EXPECT_EQ(solve_quartic(0, 0, 0, 0, 0, r), 0);
  EXPECT_EQ(solve_quartic(1, 0, 0, 0, 1, r), 0);  // x^4 + 1
  EXPECT_EQ(solve_cubic(NAN, 1, 1, 1, r), 0);
  EXPECT_EQ(solve_quadratic(1, INFINITY, 1, r), 0);
  ASSERT_EQ(solve_quadratic(1, 0, -4, r), 2);
  EXPECT_DOUBLE_EQ(r[0], -2.0);
  EXPECT_DOUBLE_EQ(r[1], 2.0);
  // Huge/tiny scales: roots are scale-covariant.
  ASSERT_EQ(solve_quadratic(1e-200, -3e-200, 2e-200, r), 2);
  EXPECT_NEAR(r[0], 1.0, 1e-14);
  EXPECT_NEAR(r[1], 2.0, 1e-14);
}

/// Real eigenvalues of the companion matrix of c (descending, c[0] != 0).
/// Returns false if the case is ambiguous for a floating-point reference
/// (nearly real complex pairs, or nearly coincident real roots).
bool companion_real_roots(const Coeffs& c, std::vector<double>& out) {
  const int n = static_cast<int>(c.size()) - 1;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j) M(0, j) = -c[j + 1] / c[0];
  for (int i = 1; i < n; ++i) M(i, i - 1) = 1.0;
  Eigen::EigenSolver<Eigen::MatrixXd> es(M, false);
  out.clear();
  for (int i = 0; i < n; ++i) {
    const std::complex<double> z = es.eigenvalues()[i];
    const double scale = std::max(1.0, std::abs(z));
    if (std::fabs(z.imag()) <= 1e-10 * scale) {
      out.push_back(z.real());
    } else if (std::fabs(z.imag()) < 1e-4 * scale) {
      return false;
    }
  }
  std::sort(out.begin(), out.end());
  for (size_t i = 1; i < out.size(); ++i) {
    if (out[i] - out[i - 1] < 1e-4 * std::max(1.0, std::fabs(out[i]))) return false;
  }
  return true;
}

TEST(PolynomialRoots, MatchesCompanionEigenvalues) {
  Rng rng(9);
  int compared = 0;
  int skipped = 0;
  for (int deg = 2; deg <= 4; ++deg) {
    for (int trial = 0; trial < 20000; ++trial) {
      Coeffs c(deg + 1);
      // Normal coefficients with a random overall scale and varied magnitudes.
      const double scale = std::pow(10.0, rng.uniform(-3.0, 3.0));
      for (auto& x : c) x = scale * rng.normal() * std::pow(10.0, rng.uniform(-1.0, 1.0));
      std::vector<double> ref;
      if (!companion_real_roots(c, ref)) {
        ++skipped;
        continue;
      }
      ++compared;
      expect_roots(solve(c), ref, 1e-7, c);
      if (HasFailure()) return;
    }
  }
  std::cout << "[ companion ] compared " << compared << ", skipped (ambiguous) " << skipped
            << "\n";
  EXPECT_GT(compared, 55000);
}

TEST(PolynomialRoots, NearBiquadraticQuartic) {
  // (x^2 - 1)(x^2 + 4) + eps x: the Ferrari resolvent root is tiny.
  for (double eps : {1e-3, 1e-6, 1e-9, 1e-12, -1e-7}) {
    const Coeffs c{1.0, 0.0, 3.0, eps, -4.0};
    std::vector<double> ref;
    ASSERT_TRUE(companion_real_roots(c, ref));
    expect_roots(solve(c), ref, 1e-9, c);
  }
  // (x^2 - 1)(x^2 - 4) + eps x
  for (double eps : {1e-3, 1e-6, 1e-9, 1e-12, -1e-7}) {
    const Coeffs c{1.0, 0.0, -5.0, eps, 4.0};
    std::vector<double> ref;
    ASSERT_TRUE(companion_real_roots(c, ref));
    expect_roots(solve(c), ref, 1e-9, c);
  }
}

}  // namespace
}  // namespace rappids
