#pragma once
// generate_forest: (ForestSpec, seed) -> Forest, deterministic and
// independent of thread count.
//
// Random streams (scenes/random.hpp), all from `seed`:
//   tree count     Rng(derive_seed({seed, kTreePositions})).poisson(rho * length * width)
//   tree k's xy    Rng(derive_seed({seed, kTreePositions, k})), uniform in the area
//   tree k's shape Rng(derive_seed({seed, kTreeShape, k}))
//   bushes         the same pattern with kBushes (count, then xy + radius of bush k)
//   rough ground   Rng(derive_seed({seed, kGround}))
// so tree k is the same tree whatever the number of trees before or after
// it: forests of one seed at densities rho1 < rho2 are nested (the denser
// one holds every candidate tree of the sparser one, and more).
//
// Clearings: a candidate tree is rejected (its index skipped, TreeInfo::index
// keeps the candidate index) if any of its cones might enter a clearing
// cylinder, i.e. if for some cone the xy distance from the clearing centre
// (start or goal xy) to the cone's axis segment projected on xy is less than
// clearing_radius + max(ra, rb). This bound is conservative (every point of
// the cone is within max(ra, rb) of its axis), so no shape enters a
// clearing. For a vertical trunk without branches and taper 1 this is
// exactly "trunk base within clearing_radius + radius", so the expected
// number of trees is rho * (area minus those disks inside it). A bush is
// rejected if its centre is within clearing_radius + radius (xy).
//
// Trunk of a tree at (x, y) with ground height g: lean l, azimuth phi give the
// axis d = (sin l cos phi, sin l sin phi, cos l); the cone runs from
// (x, y, g) - trunk_sink * d to (x, y, g) + height * d with radius r0 at the
// ground point (linearly extrapolated below it) and taper * r0 at the top.
// Branch: root on the trunk axis at `branch_height` along it, direction at
// `branch_elevation` above horizontal and a uniform azimuth, tip at trunk
// radius + `branch_length` from the axis.
//
// Rough ground: 16 plane waves cos(k . (x, y) + phase), wavelength uniform in ground_wavelength,
// direction and phase uniform, summed and scaled to RMS ground_roughness,
// sampled on a grid of spacing ground_cell over the area plus ground_margin.
#include <cstdint>

#include "scenes/forest.hpp"
#include "scenes/forest_spec.hpp"

namespace rappids {

/// Validates `spec` (std::invalid_argument) and generates the scene.
Forest generate_forest(const ForestSpec& spec, std::uint64_t seed);

/// The ground alone, as generate_forest makes it (flat z = 0 or rough).
Ground generate_ground(const ForestSpec& spec, std::uint64_t seed);

}  // namespace rappids
