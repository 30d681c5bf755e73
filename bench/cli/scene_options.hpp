#pragma once
// Scene selection options shared by the subcommands that need one forest:
// --family, --density, --seed, --rough-ground, --bushes.
#include <cstdint>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "scenes/forest_spec.hpp"

namespace rappids::cli {

struct SceneSelection {
  std::string family = "medium";   ///< a ForestSpec preset: sparse | medium | dense
  std::optional<double> density;   ///< overrides the family's density [trees/m^2]
  std::uint64_t seed = 1;          ///< scene seed
  bool rough_ground = false;
  bool bushes = false;             ///< bushes at 0.05 per m^2 when the family has none

  /// The resolved, validated spec (throws std::invalid_argument naming the field).
  ForestSpec spec() const;
};

/// Validates a seed given on the command line: an integer in [0, 2^64 - 1].
CLI::Validator seed_validator();

/// Adds the options to `sub`, writing into `s` (which must outlive parsing).
void add_scene_selection(CLI::App* sub, SceneSelection& s);

}  // namespace rappids::cli
