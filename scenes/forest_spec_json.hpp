#pragma once
// ForestSpec <-> JSON (nlohmann::json). Ranges are written as [min, max]
// arrays, angles in radians, lengths in metres, e.g.
//   {"density": 0.1, "trunk_radius": [0.1, 0.25], "rough_ground": false, ...}
#include <nlohmann/json.hpp>

#include "scenes/forest_spec.hpp"

namespace rappids {

/// Every field of `spec`, keyed by its C++ member name.
nlohmann::json forest_spec_to_json(const ForestSpec& spec);

/// `base` with the fields present in `j` replaced, then validated. Throws
/// std::invalid_argument naming the field for unknown keys, wrong types
/// (e.g. "ForestSpec.trunk_radius must be an array [min, max] of numbers")
/// and invalid values (ForestSpec::validate).
ForestSpec forest_spec_from_json(const nlohmann::json& j, ForestSpec base = {});

}  // namespace rappids
