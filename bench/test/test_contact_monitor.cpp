// Conservative advancement (bench/harness/contact_monitor.hpp) against
// querying every substep: on random 1 ms flights through generated forests
// (flat and rough ground), the first contact (substep and fraction, bit for
// bit) and the running minimum clearance after every substep must be the
// same, and most substeps must need no query.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "bench/harness/contact_monitor.hpp"
#include "scenes/forest_generator.hpp"
#include "scenes/forest_spec.hpp"
#include "scenes/ground_truth.hpp"
#include "scenes/random.hpp"

namespace rappids {
namespace {

struct Totals {
  int flights = 0, contacts = 0, ground_contacts = 0;
  long long steps = 0, contact_queries = 0, contact_skipped = 0, min_queries = 0, min_skipped = 0;
};

// One random flight of up to `steps` 1 ms substeps from the mission's start
// towards its goal: a random walk of the acceleration (|a| <= 12 m/s^2) with
// speed <= v_max, checked both ways.
void fly(const GroundTruth& truth, const Mission& mission, std::uint64_t seed, double radius, double v_max, int steps,
         Totals& tot) {
  Rng rng(seed);
  Eigen::Vector3d p = mission.start + Eigen::Vector3d(0, rng.uniform(-2, 2), rng.uniform(-0.8, 1.5));
  const Eigen::Vector3d to_goal = (mission.goal - mission.start).normalized();
  Eigen::Vector3d v = to_goal * rng.uniform(0.5, v_max);
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  ContactMonitor monitor(truth);
  MinClearanceTracker tracker(truth);
  double ref_min = std::numeric_limits<double>::infinity();
  const double dt = 1e-3;
  for (int k = 0; k < steps; ++k) {
    a += Eigen::Vector3d(rng.normal(0, 1.5), rng.normal(0, 1.5), rng.normal(0, 1.5));
    if (a.norm() > 12.0) a *= 12.0 / a.norm();
    v += a * dt;
    if (v.norm() > v_max) v *= v_max / v.norm();
    const Eigen::Vector3d p_prev = p;
    p = p + v * dt;
    // The metric first (as the loop's observer sees the substep), then the check.
    ref_min = std::min(ref_min, truth.clearance_to_trees(p));
    tracker.add(p);
    ASSERT_EQ(tracker.min_clearance(), ref_min) << "seed " << seed << " step " << k;
    const std::optional<double> ref = truth.first_contact_segment(p_prev, p, radius);
    const std::optional<double> got = monitor.first_contact_segment(p_prev, p, radius);
    ASSERT_EQ(got.has_value(), ref.has_value()) << "seed " << seed << " step " << k;
    ++tot.steps;
    if (ref) {
      ASSERT_EQ(*got, *ref) << "seed " << seed << " step " << k;
      ++tot.contacts;
      tot.ground_contacts += truth.nearest(p_prev + *ref * (p - p_prev)).kind == SurfaceKind::kGround;
      break;
    }
  }
  ++tot.flights;
  tot.contact_queries += monitor.queries();
  tot.contact_skipped += monitor.skipped();
  tot.min_queries += tracker.queries();
  tot.min_skipped += tracker.skipped();
}

TEST(ContactMonitor, SameAsEverySubstepOnRandomFlights) {
  Totals tot;
  std::uint64_t seed = 1;
  for (const bool rough : {false, true}) {
    for (const double density : {0.05, 0.2}) {
      ForestSpec spec;
      spec.density = density;
      spec.rough_ground = rough;
      spec.bush_density = 0.05;
      const Forest forest = generate_forest(spec, 7 + seed);
      const GroundTruth truth(forest.geometry);
      for (int f = 0; f < 25; ++f, ++seed) fly(truth, forest.mission, seed, 0.3, 6.0, 8000, tot);
    }
  }
  // The flights exercise both ends: contacts with trees and with the ground,
  // and long stretches without.
  EXPECT_GT(tot.contacts, 20);
  EXPECT_GT(tot.ground_contacts, 2);
  EXPECT_LT(tot.contacts, tot.flights);
  // And the bound saves most queries.
  EXPECT_GT(tot.contact_skipped, 3 * tot.contact_queries) << tot.contact_queries << " " << tot.contact_skipped;
  EXPECT_GT(tot.min_skipped, tot.min_queries) << tot.min_queries << " " << tot.min_skipped;
  EXPECT_EQ(tot.contact_queries + tot.contact_skipped, tot.steps);
  EXPECT_EQ(tot.min_queries + tot.min_skipped, tot.steps);
  std::printf("%d flights, %lld substeps, %d contacts (%d ground); collision queries %lld, skipped %lld; "
              "clearance queries %lld, skipped %lld\n",
              tot.flights, tot.steps, tot.contacts, tot.ground_contacts, tot.contact_queries, tot.contact_skipped,
              tot.min_queries, tot.min_skipped);
}

// Grazing: a straight flight past a trunk at clearance just above and just
// below radius + 1 mm, where the bound must hand over to the query.
TEST(ContactMonitor, GrazingPassIsDecidedByTheQuery) {
  SceneGeometry g;
  g.cones.push_back(Cone{Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(0, 0, 10), 0.2, 0.2});
  const GroundTruth truth(g);
  const double radius = 0.3;
  for (const double miss : {0.2 + radius + 1e-3 + 1e-6, 0.2 + radius + 1e-3 - 1e-6, 0.2 + radius - 1e-4}) {
    ContactMonitor monitor(truth);
    std::optional<double> got, ref;
    int k_got = -1, k_ref = -1;
    for (int k = 0; k < 4000; ++k) {
      const Eigen::Vector3d p0(-2 + k * 1e-3, miss, 1.5), p1(-2 + (k + 1) * 1e-3, miss, 1.5);
      if (!ref && (ref = truth.first_contact_segment(p0, p1, radius))) k_ref = k;
      if (!got && (got = monitor.first_contact_segment(p0, p1, radius))) k_got = k;
    }
    EXPECT_EQ(k_got, k_ref) << miss;
    EXPECT_EQ(got, ref) << miss;
    EXPECT_EQ(ref.has_value(), miss < 0.2 + radius + 1e-3) << miss;
  }
}

}  // namespace
}  // namespace rappids
