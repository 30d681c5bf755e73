// Records: validation, JSON round trip (NaN/inf included), deterministic
// JSON lines, error reporting.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>

#include "metrics/records.hpp"

namespace rappids {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Bit-level equality, except that any NaN equals any NaN.
bool same(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::memcmp(&a, &b, sizeof a) == 0;
}
bool same(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return same(a.x(), b.x()) && same(a.y(), b.y()) && same(a.z(), b.z());
}

void expect_same(const FrameRecord& a, const FrameRecord& b, std::size_t i) {
  SCOPED_TRACE("frame " + std::to_string(i));
  EXPECT_TRUE(same(a.t_s, b.t_s));
  EXPECT_TRUE(same(a.p_WB_true, b.p_WB_true));
  EXPECT_TRUE(same(a.v_WB_true, b.v_WB_true));
  EXPECT_TRUE(same(a.p_WB_est, b.p_WB_est));
  EXPECT_TRUE(same(a.v_WB_est, b.v_WB_est));
  EXPECT_TRUE(same(a.latency_cpu_s, b.latency_cpu_s));
  EXPECT_TRUE(same(a.latency_wall_s, b.latency_wall_s));
  EXPECT_EQ(a.candidates_sampled, b.candidates_sampled);
  EXPECT_EQ(a.candidates_better, b.candidates_better);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.pyramids_built, b.pyramids_built);
  EXPECT_EQ(a.switched, b.switched);
  EXPECT_TRUE(same(a.clearance_m, b.clearance_m));
  EXPECT_TRUE(same(a.battery_V, b.battery_V));
  EXPECT_TRUE(same(a.k_V, b.k_V));
  EXPECT_TRUE(same(a.k_M, b.k_M));
  EXPECT_EQ(a.planned, b.planned);
}

void expect_same(const EpisodeRecord& a, const EpisodeRecord& b) {
  EXPECT_EQ(a.suite, b.suite);
  EXPECT_EQ(a.variant, b.variant);
  EXPECT_EQ(a.scene_set, b.scene_set);
  EXPECT_EQ(a.scene_seed, b.scene_seed);
  EXPECT_EQ(a.episode, b.episode);
  EXPECT_EQ(a.episode_seed, b.episode_seed);
  EXPECT_EQ(a.end, b.end);
  EXPECT_EQ(a.end_message, b.end_message);
  EXPECT_TRUE(same(a.end_time_s, b.end_time_s));
  EXPECT_TRUE(same(a.time_to_goal_s, b.time_to_goal_s));
  EXPECT_TRUE(same(a.path_length_m, b.path_length_m));
  EXPECT_TRUE(same(a.mean_speed_mps, b.mean_speed_mps));
  EXPECT_TRUE(same(a.max_speed_mps, b.max_speed_mps));
  EXPECT_TRUE(same(a.max_abs_v_W, b.max_abs_v_W));
  EXPECT_TRUE(same(a.min_clearance_m, b.min_clearance_m));
  EXPECT_TRUE(same(a.tracking_error_mean_m, b.tracking_error_mean_m));
  EXPECT_TRUE(same(a.tracking_error_max_m, b.tracking_error_max_m));
  EXPECT_TRUE(same(a.latency_cpu_s.p50, b.latency_cpu_s.p50));
  EXPECT_TRUE(same(a.latency_cpu_s.p90, b.latency_cpu_s.p90));
  EXPECT_TRUE(same(a.latency_cpu_s.p99, b.latency_cpu_s.p99));
  EXPECT_TRUE(same(a.latency_cpu_s.max, b.latency_cpu_s.max));
  EXPECT_TRUE(same(a.latency_cpu_s.mean, b.latency_cpu_s.mean));
  EXPECT_EQ(a.frames_planned, b.frames_planned);
  EXPECT_EQ(a.frames_without_trajectory, b.frames_without_trajectory);
  EXPECT_TRUE(same(a.squared_jerk_integral, b.squared_jerk_integral));
  EXPECT_TRUE(same(a.mean_utility, b.mean_utility));
  EXPECT_EQ(a.status_totals, b.status_totals);
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t i = 0; i < a.frames.size(); ++i) expect_same(a.frames[i], b.frames[i], i);
}

FrameRecord frame(double t, bool planned) {
  FrameRecord f;
  f.t_s = t;
  f.p_WB_true = {0.1 + t, -0.2, 1.0 / 3.0};
  f.v_WB_true = {2.7, 1e-300, -0.0};
  f.p_WB_est = {0.1 + t + 1e-3, -0.2, 0.3333};
  f.v_WB_est = {2.69, 5e-324, 0.0};  // a denormal survives the round trip
  f.planned = planned;
  if (planned) {
    f.latency_cpu_s = 1.234e-3 * (1.0 + t);
    f.latency_wall_s = 1.5e-3;
    f.candidates_sampled = 1000;
    f.status = {600, 100, 50, 240, 10};
    f.candidates_better = 10;
    f.pyramids_built = 7;
    f.switched = t > 0.01;
  }
  f.clearance_m = t < 0.02 ? 1.75 : kInf;  // no tree in range: +inf
  f.battery_V = 16.8 - t;
  f.k_V = 1.0 + t;
  f.k_M = 0.1 + 0.2;  // not exactly 0.3
  return f;
}

EpisodeRecord episode() {
  EpisodeRecord e;
  e.suite = "paper-default";
  e.variant = "rappids+adapt";
  e.scene_set = "forest_0.2";
  e.scene_seed = std::numeric_limits<std::uint64_t>::max();
  e.episode = 17;
  e.episode_seed = 0x9e3779b97f4a7c15ULL;
  e.end = EpisodeEnd::kReached;
  e.end_message = "within 1 m of the goal \"quoted\", ünïcode";
  e.end_time_s = 14.7;
  e.time_to_goal_s = 14.7;
  e.path_length_m = 30.25;
  e.mean_speed_mps = 30.25 / 14.7;
  e.max_speed_mps = 2.7;
  e.max_abs_v_W = {2.7, 0.8, kNaN};
  e.min_clearance_m = 0.41;
  e.tracking_error_mean_m = 0.05;
  e.tracking_error_max_m = 0.21;
  for (int i = 0; i < 4; ++i) e.frames.push_back(frame(0.01 * i, i != 2));
  e.latency_cpu_s = summarize_latency(e.frames);
  e.frames_planned = 3;
  e.frames_without_trajectory = 1;
  e.squared_jerk_integral = 123.456;
  e.mean_utility = kNaN;
  e.status_totals = sum_status(e.frames);
  return e;
}

TEST(Records, EndNames) {
  for (EpisodeEnd end : {EpisodeEnd::kReached, EpisodeEnd::kCollision, EpisodeEnd::kTimeout, EpisodeEnd::kDiverged,
                         EpisodeEnd::kError}) {
    EXPECT_EQ(episode_end_from_string(to_string(end)), end);
  }
  EXPECT_EQ(to_string(EpisodeEnd::kCollision), "collision");
  EXPECT_THROW(episode_end_from_string("crashed"), std::invalid_argument);
  EXPECT_THROW(episode_end_from_string("Reached"), std::invalid_argument);
}

TEST(Records, SummaryHelpers) {
  const EpisodeRecord e = episode();
  // Planned frames 0, 1, 3: latencies 1.234e-3 * {1.00, 1.01, 1.03}.
  EXPECT_DOUBLE_EQ(e.latency_cpu_s.p50, 1.234e-3 * 1.01);
  EXPECT_DOUBLE_EQ(e.latency_cpu_s.max, 1.234e-3 * 1.03);
  EXPECT_NEAR(e.latency_cpu_s.mean, 1.234e-3 * (3.04 / 3.0), 1e-15);
  EXPECT_NEAR(e.latency_cpu_s.p90, 1.234e-3 * (1.01 + 0.8 * 0.02), 1e-15);  // h = 1.8
  EXPECT_EQ(e.status_totals.higher_cost, 1800u);
  EXPECT_EQ(e.status_totals.collision_free, 30u);
  EXPECT_EQ(e.status_totals.total(), 3000u);
  const LatencySummary none = summarize_latency({});
  EXPECT_TRUE(std::isnan(none.p50) && std::isnan(none.mean));
}

TEST(Records, JsonRoundTripIncludingNanAndInf) {
  const EpisodeRecord e = episode();
  ASSERT_NO_THROW(e.validate());
  const std::string text = to_json(e).dump();
  const EpisodeRecord back = episode_from_json(nlohmann::json::parse(text));
  expect_same(e, back);
  EXPECT_TRUE(std::signbit(back.frames[0].v_WB_true.z()));  // -0.0 kept
  EXPECT_TRUE(std::isinf(back.frames[3].clearance_m));
  // NaN is written as null.
  const auto j = nlohmann::json::parse(text);
  EXPECT_TRUE(j.at("mean_utility").is_null());
  EXPECT_TRUE(j.at("max_abs_v_W").at(2).is_null());
  EXPECT_TRUE(j.at("frames").at(2).at("latency_cpu_s").is_null());
  EXPECT_EQ(j.at("frames").at(3).at("clearance_m"), "inf");
  EXPECT_EQ(j.at("end"), "reached");
  EXPECT_EQ(j.at("schema"), kEpisodeSchema);
  // ADL hooks give the same result.
  const nlohmann::json via_adl = e;
  EXPECT_EQ(via_adl.dump(), text);
  expect_same(e, via_adl.get<EpisodeRecord>());
}

TEST(Records, JsonLineIsDeterministicAndIdempotent) {
  const EpisodeRecord e = episode();
  const std::string l1 = to_json_line(e);
  const EpisodeRecord copy = e;
  EXPECT_EQ(to_json_line(copy), l1);
  ASSERT_FALSE(l1.empty());
  EXPECT_EQ(l1.back(), '\n');
  EXPECT_EQ(l1.find('\n'), l1.size() - 1);  // one line
  const EpisodeRecord back = episode_from_json(nlohmann::json::parse(l1));
  EXPECT_EQ(to_json_line(back), l1);
  // Changing one field in the last bit changes the bytes.
  EpisodeRecord moved = e;
  moved.path_length_m = std::nextafter(moved.path_length_m, 100.0);
  EXPECT_NE(to_json_line(moved), l1);
}

TEST(Records, FramesCanBeOmitted) {
  const EpisodeRecord e = episode();
  const auto j = to_json(e, FramesInJson::kOmit);
  EXPECT_FALSE(j.contains("frames"));
  const EpisodeRecord back = episode_from_json(j);
  EXPECT_TRUE(back.frames.empty());
  EXPECT_EQ(back.status_totals, e.status_totals);
}

std::string error_of(const nlohmann::json& j) {
  try {
    episode_from_json(j);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Records, BadJsonIsRejectedWithTheFieldName) {
  const nlohmann::json good = to_json(episode());
  nlohmann::json j = good;
  j["end"] = "crashed";
  EXPECT_NE(error_of(j).find("crashed"), std::string::npos);
  j = good;
  j.erase("path_length_m");
  EXPECT_NE(error_of(j).find("path_length_m"), std::string::npos);
  j = good;
  j["scene_seed"] = "12";
  EXPECT_NE(error_of(j).find("scene_seed"), std::string::npos);
  j = good;
  j["scene_seed"] = -3;
  EXPECT_NE(error_of(j).find("scene_seed"), std::string::npos);
  j = good;
  j["schema"] = "something.else.v9";
  EXPECT_NE(error_of(j).find("schema"), std::string::npos);
  j = good;
  j["frames"][1].erase("k_M");
  const std::string msg = error_of(j);
  EXPECT_NE(msg.find("frames[1]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("k_M"), std::string::npos) << msg;
  j = good;
  j["time_to_goal_s"] = nullptr;  // reached without a time to goal
  EXPECT_NE(error_of(j).find("time_to_goal_s"), std::string::npos);
  j = good;
  j["max_speed_mps"] = "fast";
  EXPECT_NE(error_of(j).find("max_speed_mps"), std::string::npos);
  EXPECT_FALSE(error_of(nlohmann::json::array()).empty());
}

TEST(Records, Validate) {
  EpisodeRecord e = episode();
  e.end = EpisodeEnd::kCollision;  // still has a time to goal
  EXPECT_THROW(e.validate(), std::invalid_argument);
  e.time_to_goal_s = kNaN;
  EXPECT_NO_THROW(e.validate());
  e.variant.clear();
  EXPECT_THROW(e.validate(), std::invalid_argument);
  e = episode();
  e.frames[1].candidates_better = e.frames[1].candidates_sampled + 1;
  try {
    e.validate();
    ADD_FAILURE() << "accepted candidates_better > candidates_sampled";
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("frames[1]"), std::string::npos);
    EXPECT_NE(std::string(ex.what()).find("candidates_better"), std::string::npos);
  }
  FrameRecord f = frame(0.0, true);
  f.latency_cpu_s = -1e-3;
  EXPECT_THROW(f.validate(), std::invalid_argument);
  f = frame(0.0, true);
  f.battery_V = 0.0;
  EXPECT_THROW(f.validate(), std::invalid_argument);
  f = frame(0.0, true);
  f.t_s = kNaN;
  EXPECT_THROW(f.validate(), std::invalid_argument);
  f = frame(0.0, true);
  f.status.in_collision += 1;  // total exceeds candidates_sampled
  EXPECT_THROW(f.validate(), std::invalid_argument);
}

// validate() reports through scenes/check.hpp: "<Struct>.<field>
// <requirement>, got <value>", the value in its shortest form.
TEST(Records, ValidateMessagesNameFieldRequirementAndShortestValue) {
  auto message = [](const auto& r) {
    try {
      r.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  FrameRecord f = frame(0.0, true);
  f.latency_cpu_s = -1e-3;
  EXPECT_EQ(message(f), "FrameRecord.latency_cpu_s must be NaN or finite and >= 0, got -0.001");
  f = frame(0.0, true);
  f.status.in_collision += 1;
  EXPECT_EQ(message(f), "FrameRecord.status total must be <= candidates_sampled (1000), got 1001");
  f = frame(0.5, true);
  f.timing = FrameTiming{0.25, 0.125, 0.375};
  EXPECT_EQ(message(f), "FrameRecord.timing.effect_t_s must be >= t_s (0.5), got 0.375");
  EpisodeRecord e = episode();
  e.end = EpisodeEnd::kCollision;
  e.time_to_goal_s = 12.25;
  EXPECT_EQ(message(e), "EpisodeRecord.time_to_goal_s must be NaN when end = collision, got 12.25");
  e = episode();
  e.variant.clear();
  EXPECT_EQ(message(e), "EpisodeRecord.variant must not be empty, got \"\"");
  e = episode();
  e.cause = EndCause::kStuck;
  EXPECT_EQ(message(e), "EpisodeRecord.cause must be a cause of end = reached, got \"stuck\"");
  CollisionEvidence c;
  c.surface = "rock";
  EXPECT_EQ(message(c), "CollisionEvidence.surface must be one of tree, bush, ground, mesh, got \"rock\"");
  c.surface = "tree";
  c.since_plan_s = -0.1;
  EXPECT_EQ(message(c), "CollisionEvidence.since_plan_s must be NaN or >= 0, got -0.1");
  EXPECT_EQ(message(TimeoutEvidence{0.0, 1.0, 0.5}), "TimeoutEvidence.window_s must be finite and > 0, got 0");
  EXPECT_EQ(message(TimeoutEvidence{10.0, 1.0, 1.5}), "TimeoutEvidence.found_share must be NaN or in [0, 1], got 1.5");
}

TEST(Records, JsonLinesFile) {
  const auto path = std::filesystem::path(::testing::TempDir()) / "rappids_test_records.jsonl";
  std::vector<EpisodeRecord> eps;
  for (int i = 0; i < 3; ++i) {
    EpisodeRecord e = episode();
    e.episode = static_cast<std::uint64_t>(i);
    if (i == 1) {
      e.end = EpisodeEnd::kError;
      e.time_to_goal_s = kNaN;
      e.end_message = "std::runtime_error: line1\nline2";
    }
    eps.push_back(e);
  }
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << to_json_line(eps[0]) << to_json_line(eps[1]);
  }
  {
    std::ofstream out(path, std::ios::binary | std::ios::app);
    out << to_json_line(eps[2]);
  }
  const auto back = read_episode_records(path);
  ASSERT_EQ(back.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) expect_same(eps[i], back[i]);
  {
    std::ofstream out(path, std::ios::app);
    out << "\n{\"schema\": 1}\n";  // blank line, then a bad line 5
  }
  try {
    read_episode_records(path);
    ADD_FAILURE() << "bad line accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(":5:"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
  EXPECT_THROW(read_episode_records(path), std::runtime_error);
}

}  // namespace
}  // namespace rappids

namespace rappids {
namespace {

EpisodeRecord collision_episode() {
  EpisodeRecord e = episode();
  e.end = EpisodeEnd::kCollision;
  e.time_to_goal_s = kNaN;
  e.cause = EndCause::kOutsideFov;
  CollisionEvidence c;
  c.surface = "tree";
  c.contact_W = {12.5, -0.25, 1.1};
  c.frame = 211;
  c.since_plan_s = 0.4;
  c.pixel = {-12.25, 130.5};
  c.depth_m = 2.1;
  c.outside_px = 12.25;
  c.planned_depth_m = 1.9;
  c.certified_clearance_m = 0.71;
  c.tracking_error_m = 0.05;
  c.tracking_margin_m = 0.3;
  c.oracle_free = true;
  e.collision = c;
  return e;
}

TEST(Records, EndCauseAndItsEvidenceRoundTrip) {
  const EpisodeRecord e = collision_episode();
  ASSERT_NO_THROW(e.validate());
  const nlohmann::json j = to_json(e);
  EXPECT_EQ(j.at("cause"), "outside-fov");
  EXPECT_TRUE(j.at("collision").at("image_depth_m").is_null());
  EXPECT_TRUE(j.at("timeout").is_null());
  const EpisodeRecord back = episode_from_json(j);
  EXPECT_EQ(to_json(back).dump(), j.dump());
  ASSERT_TRUE(back.collision && back.collision->frame);
  EXPECT_EQ(*back.collision->frame, 211u);
  EXPECT_EQ(back.collision->pixel, e.collision->pixel);
  EXPECT_EQ(back.collision->oracle_free, std::optional<bool>(true));

  EpisodeRecord t = episode();
  t.end = EpisodeEnd::kTimeout;
  t.time_to_goal_s = kNaN;
  t.cause = EndCause::kStuck;
  t.timeout = TimeoutEvidence{10.0, 0.25, 0.1};
  const EpisodeRecord tb = episode_from_json(to_json(t));
  ASSERT_TRUE(tb.timeout);
  EXPECT_EQ(tb.cause, EndCause::kStuck);
  EXPECT_EQ(tb.timeout->progress_m, 0.25);
}

TEST(Records, ACauseMustMatchItsEndAndCarryItsEvidence) {
  EpisodeRecord e = collision_episode();
  e.cause = EndCause::kStuck;  // a timeout cause on a collision
  EXPECT_THROW(e.validate(), std::invalid_argument);
  e = collision_episode();
  e.collision.reset();  // a known collision cause without evidence
  EXPECT_THROW(e.validate(), std::invalid_argument);
  e = collision_episode();
  e.collision->surface = "rock";
  EXPECT_THROW(e.validate(), std::invalid_argument);
  e = collision_episode();
  e.collision->ground_reason = GroundReason::kThrustDeficit;  // on a tree
  EXPECT_THROW(e.validate(), std::invalid_argument);
  nlohmann::json j = to_json(collision_episode());
  j.at("collision").erase("since_plan_s");
  EXPECT_THROW(episode_from_json(j), std::invalid_argument);
  j = to_json(collision_episode());
  j["cause"] = "bogus";
  EXPECT_THROW(episode_from_json(j), std::invalid_argument);
}

// Records written before causes (schema v1) still read: the cause is
// unknown, except for the trivially known reached and error.
TEST(Records, SchemaV1RecordsReadWithUnknownCauses) {
  for (const auto& [end, cause] : {std::pair{EpisodeEnd::kReached, EndCause::kReached},
                                   std::pair{EpisodeEnd::kCollision, EndCause::kUnknown},
                                   std::pair{EpisodeEnd::kTimeout, EndCause::kUnknown},
                                   std::pair{EpisodeEnd::kError, EndCause::kError}}) {
    EpisodeRecord e = episode();
    e.end = end;
    if (end != EpisodeEnd::kReached) e.time_to_goal_s = kNaN;
    nlohmann::json j = to_json(e);
    j["schema"] = std::string(kEpisodeSchemaV1);
    j.erase("cause");
    j.erase("collision");
    j.erase("timeout");
    const EpisodeRecord back = episode_from_json(j);
    EXPECT_EQ(back.cause, cause) << to_string(end);
    EXPECT_FALSE(back.collision.has_value());
  }
  nlohmann::json j = to_json(episode());
  j.erase("cause");  // v2 without its cause
  EXPECT_THROW(episode_from_json(j), std::invalid_argument);
}

}  // namespace
}  // namespace rappids
