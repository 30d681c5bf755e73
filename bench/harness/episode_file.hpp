#pragma once
// The self-contained JSON file of one flown episode (written by `fly` and
// `replay`; read by scripts/plot_flight.py to draw the paper's Fig. 8-11),
// and the top-down map PNG of its path.
//
// Layout (one JSON object, keys sorted):
//   provenance   provenance(command line) of the writing process
//   scene        {family: ForestSpec preset, seed: scene seed, spec: forest_spec_to_json}
//   variant      to_json(VariantSpec)   (name, v_max_mps, ...)
//   config       to_json(EpisodeConfig) the resolved configuration flown
//   forest       forest_json(): every cone and sphere, area, start, goal
//   episode      the EpisodeRecord's JSON (with its frames if recorded)
// plus whatever the writer adds (replay: "suite", "replay").
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/harness/episode_config.hpp"
#include "bench/harness/variant.hpp"
#include "metrics/records.hpp"
#include "scenes/forest.hpp"
#include "scenes/forest_spec.hpp"

namespace rappids {

/// The scene an episode flew.
struct EpisodeScene {
  std::string family = "medium";  ///< the ForestSpec preset it was built from
  std::uint64_t seed = 0;         ///< scene seed
  ForestSpec spec;                ///< the resolved spec
};

/// The forest's shapes: cones as rows [ax, ay, az, bx, by, bz, ra, rb],
/// spheres as [x, y, z, r] (column names under *_columns), area_min/max
/// [x, y], start and goal [x, y, z] [m].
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
