#pragma once
// Real roots of low-degree polynomials, coefficients in descending powers.
// Each solver writes the distinct real roots, sorted ascending, to `roots`
// and returns how many there are; a root of even multiplicity is reported
// once. Leading coefficients that are zero (or negligible relative to the
// others) degrade the polynomial to the next lower degree.
namespace rappids {

/// a x^2 + b x + c = 0
int solve_quadratic(double a, double b, double c, double roots[2]);
/// a x^3 + b x^2 + c x + d = 0
int solve_cubic(double a, double b, double c, double d, double roots[3]);
/// a x^4 + b x^3 + c x^2 + d x + e = 0
int solve_quartic(double a, double b, double c, double d, double e, double roots[4]);

}  // namespace rappids
