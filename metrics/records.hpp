#pragma once
// Typed, self-describing benchmark records (in the spirit of OMPL's
// benchmark logs): one FrameRecord per control/planning cycle, one
// EpisodeRecord per flight. Field names are the JSON keys and CSV columns.
// Quantities that do not exist for a record (e.g. latency on a frame where
// the planner did not run, time to goal of a failed flight) are NaN in C++
// and null in JSON.
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "metrics/end_cause.hpp"
#include "planners/candidate_status.hpp"  // StatusCounts, PlannerStageTimes (header-only)

namespace rappids {

/// Schema tag written into every episode JSON object and checked on reading.
/// v2 added the end cause and its evidence (cause, collision, timeout); v1
/// records still read, with cause "unknown" (or "reached" / "error").
inline constexpr std::string_view kEpisodeSchema = "rappids-bench.episode.v2";
inline constexpr std::string_view kEpisodeSchemaV1 = "rappids-bench.episode.v1";

/// How an episode ended.
enum class EpisodeEnd {
  kReached,    ///< came within the goal radius
  kCollision,  ///< ground truth reported a collision
  kTimeout,    ///< ran out of simulated time
  kDiverged,   ///< the vehicle state left its sane envelope (NaN, runaway)
  kError,      ///< the run failed with an exception (see end_message)
};
/// "reached", "collision", "timeout", "diverged", "error".
std::string_view to_string(EpisodeEnd end);
/// Inverse of to_string; throws std::invalid_argument naming an unknown name.
EpisodeEnd episode_end_from_string(std::string_view name);

/// One cycle of one episode. Positions/velocities are of the body B in the
/// world W [m, m/s]; "true" is the simulator's state, "est" the planner's input.
/// When a frame's plan takes effect with planner latency in the loop
/// (EpisodeSettings.planner_latency not none).
struct FrameTiming {
  double camera_latency_s = 0.0;   ///< age of the image when the planner took it [s]
  double planner_latency_s = 0.0;  ///< the planner's time applied (modelled or measured) [s]
  double effect_t_s = 0.0;         ///< when the plan (if any) takes effect [s]: t_s + planner_latency_s
  bool operator==(const FrameTiming&) const = default;
};

struct FrameRecord {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double t_s = 0.0;                                   ///< simulated time [s], >= 0
  Eigen::Vector3d p_WB_true = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Vector3d v_WB_true = Eigen::Vector3d::Zero();  ///< [m/s]
  Eigen::Vector3d p_WB_est = Eigen::Vector3d::Zero();   ///< [m]
  Eigen::Vector3d v_WB_est = Eigen::Vector3d::Zero();   ///< [m/s]
  double latency_cpu_s = kNaN;   ///< planner thread CPU time [s]; NaN if not planned
  double latency_wall_s = kNaN;  ///< planner wall time [s]; NaN if not planned
  std::uint64_t candidates_sampled = 0;  ///< candidate trajectories evaluated
  std::uint64_t candidates_better = 0;   ///< candidates better than the current best (= status.collision_free)
  StatusCounts status;                   ///< outcome counts of the evaluated candidates
  std::uint64_t pyramids_built = 0;      ///< pyramids inflated this frame
  bool switched = false;                 ///< the executed trajectory changed this frame
  double clearance_m = kNaN;             ///< ground-truth distance to the nearest tree [m] (negative: penetration)
  double battery_V = kNaN;               ///< battery voltage [V], > 0
  double k_V = 1.0;                      ///< thrust adaptation voltage factor [-]
  double k_M = 1.0;                      ///< thrust adaptation model factor [-]
  bool planned = false;                  ///< the planner ran this frame
  /// Modelled planner time on the suite's platform [s] (deterministic);
  /// NaN without a platform, and then not written (optional on read).
  double model_time_s = kNaN;
  /// Only with planner latency in the loop (written only then).
  std::optional<FrameTiming> timing;

  /// Throws std::invalid_argument naming the field and value: t_s finite
  /// and >= 0; latencies NaN or >= 0 and finite; candidates_better and
  /// status.total() <= candidates_sampled; battery_V NaN or > 0; k_V, k_M
  /// finite; vectors NaN-free is NOT required (diverged runs may record NaN).
  void validate() const;
};

/// Per-episode summary of the planner's CPU time per planned frame [s];
/// NaN when nothing was planned.
struct LatencySummary {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double p50 = kNaN, p90 = kNaN, p99 = kNaN, max = kNaN, mean = kNaN;
};

/// One flight. Keys (variant, scene_set, scene_seed, episode) identify it
/// within a suite; paired comparisons match on (scene_set, scene_seed, episode).
struct EpisodeRecord {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::string suite;           ///< suite name
  std::string variant;         ///< planner/vehicle variant name (non-empty)
  std::string scene_set;       ///< scene set name (non-empty)
  std::uint64_t scene_seed = 0;    ///< seed of the scene
  std::uint64_t episode = 0;       ///< episode index within the scene set
  std::uint64_t episode_seed = 0;  ///< seed of the episode's noise streams
  EpisodeEnd end = EpisodeEnd::kError;
  std::string end_message;     ///< human-readable detail (error text, collision site)
  EndCause cause = EndCause::kUnknown;  ///< why it ended (end_of(cause) == end unless unknown)
  std::optional<CollisionEvidence> collision;  ///< iff end == kCollision and the cause is known
  std::optional<TimeoutEvidence> timeout;      ///< iff end == kTimeout and the cause is known
  double end_time_s = kNaN;    ///< simulated time at the end [s]
  double time_to_goal_s = kNaN;  ///< [s]; finite iff end == kReached, else NaN
  double path_length_m = kNaN;   ///< length of the true path [m]
  double mean_speed_mps = kNaN;  ///< path length / end time [m/s]
  double max_speed_mps = kNaN;   ///< max |v| [m/s]
  Eigen::Vector3d max_abs_v_W = Eigen::Vector3d::Constant(kNaN);  ///< max |v_x|, |v_y|, |v_z| [m/s]
  double min_clearance_m = kNaN;        ///< min ground-truth clearance [m]
  double tracking_error_mean_m = kNaN;  ///< mean |p_ref - p_true| [m]
  double tracking_error_max_m = kNaN;   ///< max |p_ref - p_true| [m]
  LatencySummary latency_cpu_s;         ///< planner CPU time per planned frame [s]
  std::uint64_t frames_planned = 0;             ///< frames on which the planner ran
  std::uint64_t frames_without_trajectory = 0;  ///< fallback frames: no trajectory at all
  double squared_jerk_integral = kNaN;  ///< integral of |jerk|^2 of the executed reference [m^2/s^5]
  double mean_utility = kNaN;           ///< mean utility (planner cost) of the chosen trajectories
  StatusCounts status_totals;           ///< status counts summed over the episode
  /// Planner wall time per stage summed over the episode [s] (measured, so
  /// not part of the deterministic record; absent in older records: zeros).
  PlannerStageTimes planner_stage_wall_s;
  std::vector<FrameRecord> frames;      ///< per-frame log (may be empty)

  /// Throws std::invalid_argument naming the field and value: variant and
  /// scene_set non-empty; time_to_goal_s finite and >= 0 iff reached, NaN
  /// otherwise; counts and distances non-negative where defined; cause of
  /// the end's family (or unknown) with its evidence as documented; every
  /// frame valid (the message names the frame index).
  void validate() const;
};

/// The latency summary of the planned frames (type-7 quantiles of
/// latency_cpu_s over frames with planned == true and a non-NaN latency).
LatencySummary summarize_latency(std::span<const FrameRecord> frames);

/// Sum of the status counts of all frames.
StatusCounts sum_status(std::span<const FrameRecord> frames);

// ---- JSON (records_json.cpp) ---------------------------------------------
// Doubles: NaN <-> null, +-infinity <-> "inf" / "-inf" (strings), finite
// values as JSON numbers (nlohmann prints the shortest string that reads
// back to the same double). Vectors are [x, y, z]. Keys are sorted (nlohmann
// default), so the same record always gives the same bytes. Reading rejects
// missing fields, wrong types, unknown end names and a wrong schema tag
// (std::invalid_argument with the field name) and validates the record.

/// Whether an episode's JSON carries its frames.
enum class FramesInJson { kInclude, kOmit };

nlohmann::json to_json(const FrameRecord& frame);
FrameRecord frame_from_json(const nlohmann::json& j);
nlohmann::json to_json(const EpisodeRecord& episode, FramesInJson frames = FramesInJson::kInclude);
/// A missing "frames" key reads as an empty frames vector.
EpisodeRecord episode_from_json(const nlohmann::json& j);

// nlohmann ADL hooks, so j.get<EpisodeRecord>() and json(j) = rec work.
void to_json(nlohmann::json& j, const FrameRecord& frame);
void from_json(const nlohmann::json& j, FrameRecord& frame);
void to_json(nlohmann::json& j, const EpisodeRecord& episode);
void from_json(const nlohmann::json& j, EpisodeRecord& episode);

/// One JSON-lines line (compact JSON + '\n'); same record -> same bytes.
std::string to_json_line(const EpisodeRecord& episode, FramesInJson frames = FramesInJson::kInclude);

/// The episodes of a JSON-lines file, plain or gzip (read by
/// record_lines.hpp: blank lines skipped, a torn last line dropped). A
/// missing or unreadable file or a malformed line is a std::runtime_error, a
/// line that is no valid EpisodeRecord a std::invalid_argument; each names
/// the file (and the 1-based line).
std::vector<EpisodeRecord> read_episode_records(const std::filesystem::path& path);

// ---- Frames CSV (frames_csv.cpp) -------------------------------------------

/// Column names of the frames CSV, in order: variant, scene_set, seed
/// (= scene_seed), episode, then the FrameRecord fields with vectors split
/// into _x/_y/_z and status counts prefixed "status_". Booleans are 0/1, NaN
/// is an empty cell, infinities are "inf"/"-inf", doubles use the shortest
/// round-trip representation; strings are quoted (RFC 4180) when needed.
std::vector<std::string> frames_csv_columns();

/// Writes one gzip-compressed CSV row per frame of every episode (header
/// row first) to `path`. Writes to "<path>.tmp" and renames on success, so
/// an existing file is never left half-written. Throws std::runtime_error
/// naming the path on I/O failure.
void write_frames_csv_gz(const std::filesystem::path& path, const std::vector<EpisodeRecord>& episodes);

}  // namespace rappids
