#include "scenes/forest_spec.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "scenes/check.hpp"

namespace rappids {
namespace {

constexpr double kHalfPi = 1.5707963267948966;
// Sanity caps so a typo cannot exhaust memory.
constexpr double kMaxExpectedCount = 1e6;   // trees or bushes per scene

// "about 2.35e+06": the estimates are not exact, three digits say enough.
std::string about(double v) {
  std::ostringstream os;
  os.precision(3);
  os << v;
  return os.str();
}

[[noreturn]] void too_costly(const std::string& field, double value, const std::string& what, double asked,
                             double limit, const std::string& how) {
  check::fail("ForestSpec." + field,
              "must keep the scene within the limit of " + about(limit) + " " + what + " (it would hold about " +
                  about(asked) + " " + what + ": " + how + ")",
              value);
}

[[noreturn]] void fail(const std::string& field, double value, const std::string& rule) {
  check::fail("ForestSpec." + field, rule, value);
}

void check_finite(const std::string& field, double v) { check::finite("ForestSpec." + field, v); }
void check_positive(const std::string& field, double v) { check::positive("ForestSpec." + field, v); }
void check_nonnegative(const std::string& field, double v) { check::non_negative("ForestSpec." + field, v); }
void check_range(const std::string& field, const Interval& r) {
  check_finite(field + ".min", r.min);
  check_finite(field + ".max", r.max);
  if (r.min > r.max) fail(field + ".min", r.min, "must be <= " + field + ".max (" + check::number(r.max) + ")");
}
void check_positive_range(const std::string& field, const Interval& r) {
  check_range(field, r);
  if (!(r.min > 0.0)) fail(field + ".min", r.min, "must be > 0");
}
void check_unit_range(const std::string& field, const Interval& r) {  // within (0, 1]
  check_positive_range(field, r);
  if (!(r.max <= 1.0)) fail(field + ".max", r.max, "must be in (0, 1]");
}

}  // namespace

void ForestSpec::validate() const {
  check_positive("length", length);
  check_positive("width", width);
  check_nonnegative("density", density);
  if (density * length * width > kMaxExpectedCount)
    fail("density", density, "must keep the expected tree count density*length*width <= 1e6");

  check_positive_range("trunk_radius", trunk_radius);
  check_positive_range("trunk_height", trunk_height);
  check_unit_range("taper", taper);
  check_nonnegative("max_lean", max_lean);
  if (!(max_lean < kHalfPi)) fail("max_lean", max_lean, "must be < pi/2");
  check_nonnegative("trunk_sink", trunk_sink);

  check::at_least("ForestSpec.branch_count.min", branch_count.min, 0);
  check::require(branch_count.min <= branch_count.max, "ForestSpec.branch_count.min",
                 "must be <= branch_count.max (" + check::number(branch_count.max) + ")", branch_count.min);
  check::require(branch_count.max <= 1000, "ForestSpec.branch_count.max", "must be <= 1000", branch_count.max);
  check_positive_range("branch_length", branch_length);
  check_positive_range("branch_radius", branch_radius);
  check_unit_range("branch_taper", branch_taper);
  check_range("branch_height", branch_height);
  if (branch_height.min < 0.0) fail("branch_height.min", branch_height.min, "must be >= 0");
  check_range("branch_elevation", branch_elevation);
  if (branch_elevation.min < -kHalfPi) fail("branch_elevation.min", branch_elevation.min, "must be >= -pi/2");
  if (branch_elevation.max > kHalfPi) fail("branch_elevation.max", branch_elevation.max, "must be <= pi/2");

  check_nonnegative("bush_density", bush_density);
  if (bush_density * length * width > kMaxExpectedCount)
    fail("bush_density", bush_density, "must keep the expected bush count bush_density*length*width <= 1e6");
  check_positive_range("bush_radius", bush_radius);
  check::in_range("ForestSpec.bush_lift", bush_lift, -1.0, 1.0);

  check_nonnegative("ground_roughness", ground_roughness);
  check_positive_range("ground_wavelength", ground_wavelength);
  check_positive("ground_cell", ground_cell);
  check_nonnegative("ground_margin", ground_margin);
  check_nonnegative("clearing_radius", clearing_radius);
  check_nonnegative("flight_height", flight_height);
  check_positive("goal_distance", goal_distance);
  if (goal_distance > length) fail("goal_distance", goal_distance, "must be <= length (" + check::number(length) + ")");

  // What the scene costs, from the spec alone: refused before anything is built.
  const SceneCost c = cost();
  if (c.shapes > SceneCost::kMaxShapes)
    too_costly("density", density, "shapes", c.shapes, SceneCost::kMaxShapes,
               "expected trees x (1 + mean branch_count) + bushes = " + std::to_string(static_cast<long long>(c.trees)) +
                   " x " + std::to_string(2 + branch_count.min + branch_count.max) + "/2 + " +
                   std::to_string(static_cast<long long>(c.bushes)));
  if (c.ground_vertices > SceneCost::kMaxGroundVertices)
    too_costly("ground_cell", ground_cell, "ground vertices", c.ground_vertices, SceneCost::kMaxGroundVertices,
               "rough ground over the area plus ground_margin at ground_cell " + check::number(ground_cell) + " m");
  if (c.bytes > SceneCost::kMaxBytes)
    too_costly("density", density, "bytes", c.bytes, SceneCost::kMaxBytes, "1500 per shape plus 48 per ground vertex");
}

SceneCost ForestSpec::cost() const {
  SceneCost c;
  const double area = length * width;
  c.trees = density * area;
  c.bushes = bush_density * area;
  c.shapes = c.trees * (1.0 + 0.5 * (static_cast<double>(branch_count.min) + branch_count.max)) + c.bushes;
  if (rough_ground) {
    const double nx = (length + 2.0 * ground_margin) / ground_cell + 2.0;
    const double ny = (width + 2.0 * ground_margin) / ground_cell + 2.0;
    c.ground_vertices = nx * ny;
  }
  c.bytes = c.shapes * SceneCost::kBytesPerShape + c.ground_vertices * SceneCost::kBytesPerGroundVertex;
  return c;
}

std::vector<std::string> ForestSpec::preset_names() { return {"sparse", "medium", "dense"}; }

ForestSpec ForestSpec::preset(std::string_view name) {
  ForestSpec s;
  if (name == "sparse") {
    s.density = 0.05;
  } else if (name == "medium") {
    s.density = 0.1;
  } else if (name == "dense") {
    s.density = 0.2;
  } else {
    std::string names;
    for (const auto& n : preset_names()) names += (names.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown forest family '" + std::string(name) + "' (valid: " + names + ")");
  }
  return s;
}

}  // namespace rappids
