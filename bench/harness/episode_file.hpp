#pragma once
// The self-contained JSON file of one flown episode (written by `fly` and
// `replay`; read by scripts/plot_flight.py to draw the paper's Fig. 8-11),
// and the top-down map PNG of its path.
//
// Layout (one JSON object, keys sorted):
//   provenance   provenance(command line) of the writing process
//   scene        {family: ForestSpec preset, seed: scene seed, spec: forest_spec_to_json}, or for a
//                mesh scene {family: "mesh", seed, mesh: mesh_scene_spec_to_json}
//   variant      to_json(VariantSpec)   (name, v_max_mps, ...)
//   config       to_json(EpisodeConfig) the resolved configuration flown
//   forest       forest_json(): every cone, sphere and mesh triangle, area, start, goal
//   episode      the EpisodeRecord's JSON (with its frames if recorded)
// plus whatever the writer adds (replay: "suite", "replay").
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/harness/episode_config.hpp"
#include "bench/harness/suite.hpp"
#include "bench/harness/variant.hpp"
#include "metrics/records.hpp"
#include "scenes/forest.hpp"
#include "scenes/forest_spec.hpp"
#include "scenes/mesh_scene.hpp"

namespace rappids {

/// The scene an episode flew.
struct EpisodeScene {
  std::string family = "medium";  ///< the ForestSpec preset it was built from ("mesh" for a mesh scene)
  std::uint64_t seed = 0;         ///< scene seed
  ForestSpec spec;                ///< the resolved spec (a forest's)
  /// A mesh scene set's spec (its scene seed - first_seed is file x mission);
  /// empty for a forest.
  std::optional<MeshSceneSpec> mesh;

  /// The clearings' radius a map tints [m]: the spec's for a forest, 0 for
  /// a mesh scene (it has none).
  double clearing_radius() const { return mesh ? 0.0 : spec.clearing_radius; }
};

/// Scene `seed` of a suite's scene set, as episode files describe it.
EpisodeScene episode_scene_of(const SuiteSceneSet& set, std::uint64_t seed);

/// The scene's shapes: cones as rows [ax, ay, az, bx, by, bz, ra, rb],
/// spheres as [x, y, z, r] (column names under *_columns), area_min/max
/// [x, y], start and goal [x, y, z] [m]; for a scene with triangles also
/// mesh {vertices [[x, y, z]] (rounded to float, as rendered), triangles
/// [[i, j, k]] (0-based), solid [per triangle: +1 / -1 its component is a
/// closed solid, outward / inside out; 0 an open surface]} (not written for
/// a forest, whose files keep their bytes). The whole mesh: a user's large mesh makes a large file.
nlohmann::json forest_json(const Forest& forest);

/// The episode file's object (layout above); `episode` is the record's JSON.
nlohmann::json episode_file_json(const std::string& command_line, const EpisodeScene& scene,
                                 const VariantSpec& variant, const EpisodeConfig& config, const Forest& forest,
                                 const nlohmann::json& episode);

/// Writes the top-down map of `forest` with the true path of `frames`
/// (p_WB_true) drawn on it as a PNG; clearings tinted with `clearing_radius`
/// [m]. Throws std::runtime_error naming the path on I/O failure.
void write_path_map_png(const std::filesystem::path& path, const Forest& forest,
                        const std::vector<FrameRecord>& frames, double clearing_radius);

}  // namespace rappids
