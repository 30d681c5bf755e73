#pragma once
// Scene selection options shared by the subcommands that need one scene
// (scene, render, fly): a forest from --family, --density, --seed,
// --rough-ground, --bushes, or scene --seed of a suite's scene set
// (--suite FILE [--set NAME]), forest or mesh alike, through Suite::scene.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench/harness/episode_file.hpp"
#include "bench/harness/suite.hpp"
#include "scenes/forest.hpp"
#include "scenes/forest_spec.hpp"

namespace rappids::cli {

/// The scene a command works on.
struct SelectedScene {
  Forest forest;                 ///< the geometry and mission (a mesh scene has no trees)
  std::string name;              ///< the forest family, or the suite's scene set name
  std::uint64_t seed = 0;        ///< scene seed
  EpisodeScene scene;            ///< what episode files record of it (spec or mesh spec)
  std::optional<Suite> suite;    ///< with --suite: the suite, and the set's index in it
  std::size_t set_index = 0;

  bool is_mesh() const { return scene.mesh.has_value(); }
  /// The scene set (with --suite only).
  const SuiteSceneSet& set() const { return suite.value().scene_sets.at(set_index); }
  /// {family, seed, spec} for a forest of the options (as before suites
  /// could be named); with --suite also {suite: {name, source}, scene_set},
  /// and for a mesh scene {family: "mesh", mesh: mesh_scene_spec_to_json}
  /// instead of the spec.
  nlohmann::json to_json() const;
};

struct SceneSelection {
  std::string family = "medium";   ///< a ForestSpec preset: sparse | medium | dense
  std::optional<double> density;   ///< overrides the family's density [trees/m^2]
  std::uint64_t seed = 1;          ///< scene seed (with --suite: default the set's first seed)
  bool rough_ground = false;
  bool bushes = false;             ///< bushes at 0.05 per m^2 when the family has none
  std::string suite;               ///< a suite file: its scene set `set`'s scene `seed`
  std::string set;                 ///< the suite's scene set (default: its only one)

  /// The resolved, validated spec of the forest options (throws
  /// std::invalid_argument naming the field).
  ForestSpec spec() const;
  /// The scene: the forest options' forest, or the suite's scene (forest or
  /// mesh, Suite::scene). Throws std::invalid_argument for forest options
  /// given with --suite, --set without --suite, an unknown set (naming the
  /// sets), --set missing where the suite has several, and what load_suite
  /// and Suite::scene throw (a seed outside a mesh set, a bad mesh).
  SelectedScene resolve() const;

  // Filled by add_scene_selection: whether an option was given.
  std::vector<CLI::Option*> forest_options;
  CLI::Option* seed_option = nullptr;
};

/// Validates a seed given on the command line: an integer in [0, 2^64 - 1].
CLI::Validator seed_validator();

/// Adds the options to `sub`, writing into `s` (which must outlive parsing).
void add_scene_selection(CLI::App* sub, SceneSelection& s);

}  // namespace rappids::cli
