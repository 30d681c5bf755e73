#include "bench/checks/monte_carlo_check.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <string>

#include "planners/planner.hpp"
#include "planners/velocity_admissibility.hpp"
#include "scenes/check.hpp"
#include "scenes/depth_camera.hpp"
#include "scenes/embree_device.hpp"
#include "scenes/embree_scene.hpp"
#include "scenes/forest_generator.hpp"
#include "scenes/forest_spec.hpp"
#include "scenes/ground_truth.hpp"

namespace rappids {

namespace {

// derive_seed tags, so that no two streams collide.
constexpr std::uint64_t kTagSource[3] = {0x5359'4e54ULL /*synthetic*/, 0x464f'5245ULL /*forest*/,
                                         0x464c'494eULL /*forest-line*/};
enum Tag : std::uint64_t {
  kImage = 1, kForest = 2, kPose = 3, kFrameNoise = 4,
  kTiming = 11, kBudget = 12, kConservativeness = 13, kPlannerSeed = 14,
};
std::uint64_t source_tag(CheckSceneSource s) { return kTagSource[static_cast<int>(s)]; }

using Clock = std::chrono::steady_clock;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

const char* to_string(CheckSceneSource s) {
  switch (s) {
    case CheckSceneSource::kForest: return "forest";
    case CheckSceneSource::kForestLine: return "forest-line";
    default: return "synthetic";
  }
}

CheckSceneSource check_scene_source_from_string(const std::string& name) {
  if (name == "synthetic") return CheckSceneSource::kSynthetic;
  if (name == "forest") return CheckSceneSource::kForest;
  if (name == "forest-line") return CheckSceneSource::kForestLine;
  throw std::invalid_argument("scene source must be synthetic, forest or forest-line, got '" + name + "'");
}

// ---------------------------------------------------------------------------
// Specs

void ForestViewSpec::validate() const {
  (void)ForestSpec::preset(preset);  // throws for an unknown name
  check::positive("ForestViewSpec.body_height", body_height);
  check::finite("ForestViewSpec.x_min", x_min);
  check::greater("ForestViewSpec.x_max", x_max, x_min, "x_min");
  check::non_negative("ForestViewSpec.y_half", y_half);
  check::non_negative("ForestViewSpec.min_clearance", min_clearance);
}

void CheckTrajectoryDistribution::validate() const {
  check::non_negative("CheckTrajectoryDistribution.v_lateral", v_lateral);
  check::non_negative("CheckTrajectoryDistribution.v_forward_max", v_forward_max);
  check::non_negative("CheckTrajectoryDistribution.a_lateral", a_lateral);
  check::require(fov_margin >= 0.0 && fov_margin < 0.5, "CheckTrajectoryDistribution.fov_margin", "must be in [0, 0.5)",
                 fov_margin);
  endpoints.validate();
}

CollisionCheckerConfig MonteCarloCheckConfig::default_collision() {
  CollisionCheckerConfig c;
  c.planning_radius = 0.46;
  c.min_check_distance = 1.0;
  c.fov_clearance = 0.26;  // the original's physical vehicle radius: 101 px at f = 386
  return c;
}

std::vector<double> MonteCarloCheckConfig::log_spaced(double lo, double hi, int n) {
  if (!(lo > 0.0 && hi >= lo && n >= 1)) throw std::invalid_argument("log_spaced needs 0 < lo <= hi and n >= 1");
  if (n == 1) return {lo};
  std::vector<double> v(static_cast<std::size_t>(n));
  const double step = std::log(hi / lo) / (n - 1);
  for (int i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = lo * std::exp(step * i);
  v.back() = hi;
  return v;
}

void MonteCarloCheckConfig::validate() const {
  intrinsics.validate();
  collision.validate();
  trajectories.validate();
  synthetic.validate();
  forest.validate();
  check::at_least("MonteCarloCheckConfig.scenes", scenes, 1);
  check::at_least("MonteCarloCheckConfig.timing_trajectories", timing_trajectories, 1);
  check::require(timing_pyramid_time_s == -1.0 || (timing_pyramid_time_s > 0.0 && std::isfinite(timing_pyramid_time_s)),
                 "MonteCarloCheckConfig.timing_pyramid_time_s", "must be -1 (unlimited) or finite and > 0",
                 timing_pyramid_time_s);
  if (budgets_s.empty()) check::fail_text("MonteCarloCheckConfig.budgets_s", "must not be empty", "[]");
  for (std::size_t i = 0; i < budgets_s.size(); ++i)
    check::require(budgets_s[i] > 0.0 && budgets_s[i] <= 10.0, check::indexed("MonteCarloCheckConfig.budgets_s", i),
                   "must be in (0, 10] [s]", budgets_s[i]);
  input_limits.validate();
  if (max_pyramids.empty()) check::fail_text("MonteCarloCheckConfig.max_pyramids", "must not be empty", "[]");
  for (std::size_t i = 0; i < max_pyramids.size(); ++i)
    check::require(max_pyramids[i] == -1 || max_pyramids[i] > 0, check::indexed("MonteCarloCheckConfig.max_pyramids", i),
                   "must be -1 (unlimited) or > 0", max_pyramids[i]);
  check::at_least("MonteCarloCheckConfig.conservativeness_trajectories", conservativeness_trajectories, 1);
  check::require(brute_force_spacing > 0.0 && brute_force_spacing <= 0.1, "MonteCarloCheckConfig.brute_force_spacing",
                 "must be in (0, 0.1]", brute_force_spacing);
}

MonteCarloCheckConfig far_check_config(const std::string& setting, int scenes, int trajectories) {
  if (setting != "A" && setting != "B")
    throw std::invalid_argument("far_check_config: setting must be A or B, got '" + setting + "'");
  MonteCarloCheckConfig c;
  c.scenes = scenes;
  c.conservativeness_trajectories = trajectories;
  c.trajectories.endpoints = EndpointRanges{1.5, 4.0, 1.5, 3.0};
  c.trajectories.fov_margin = 0.0;
  c.max_pyramids = {1, 2, 4, 8, 16, -1};
  c.pyramid_time_budgets_s = {1.81e-3, 5e-3};
  c.collision.min_check_distance = 1.0;
  c.collision.planning_radius = setting == "A" ? 0.6 : 0.46;
  c.collision.fov_clearance = setting == "A" ? 0.0 : 0.26;
  c.validate();
  return c;
}

// ---------------------------------------------------------------------------
// Images, states, trajectories

CheckInitialState draw_check_state(const CheckTrajectoryDistribution& d, Rng& rng) {
  CheckInitialState s;
  const double vx = rng.uniform(-d.v_lateral, d.v_lateral);
  const double vy = rng.uniform(-d.v_lateral, d.v_lateral);
  const double vz = rng.uniform(0.0, d.v_forward_max);
  const double ay = rng.uniform(-d.a_lateral, d.a_lateral);
  s.v0_C = Eigen::Vector3d(vx, vy, vz);
  s.a0_C = Eigen::Vector3d(0.0, -ay, 0.0);
  return s;
}

std::vector<Trajectory> draw_check_trajectories(const CheckTrajectoryDistribution& d, const PinholeIntrinsics& K,
                                                const CheckInitialState& state, int n, Rng& rng) {
  FovSampler sampler(d.fov_margin, d.endpoints);
  SamplerContext ctx;
  ctx.intrinsics = &K;
  ctx.v0_C = state.v0_C;
  ctx.a0_C = state.a0_C;
  sampler.begin_frame(ctx);
  std::vector<Trajectory> out;
  out.reserve(static_cast<std::size_t>(std::max(0, n)));
  for (int i = 0; i < n; ++i) {
    const Candidate c = sampler.sample(ctx, rng);
    out.emplace_back(Eigen::Vector3d::Zero(), state.v0_C, state.a0_C, c.pT_C, c.T);
  }
  return out;
}

// ---------------------------------------------------------------------------
// Statistics and scenes

SampleStats sample_stats(std::vector<double> values) {
  SampleStats s;
  s.count = static_cast<int>(values.size());
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  s.min = values.front();
  s.max = values.back();
  s.median = values[values.size() / 2];
  s.mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
  return s;
}

nlohmann::json to_json(const SampleStats& s) {
  return {{"count", s.count}, {"mean", s.mean}, {"median", s.median}, {"min", s.min}, {"max", s.max}};
}

CheckScene make_check_scene(CheckSceneSource source, const MonteCarloCheckConfig& config, int index) {
  const std::uint64_t tag = source_tag(source);
  const auto idx = static_cast<std::uint64_t>(index);
  CheckScene out;
  if (source == CheckSceneSource::kSynthetic) {
    Rng rng(derive_seed({config.seed, tag, idx, kImage}));
    out.depth = make_synthetic_image(config.intrinsics, config.synthetic, rng);
    return out;
  }
  if (source == CheckSceneSource::kForestLine) {
    constexpr int kPoses = 6;
    constexpr double kDensities[3] = {0.05, 0.1, 0.2};
    const int i = index % 54;
    ForestSpec spec = ForestSpec::preset("medium");
    spec.density = kDensities[i / 18];
    out.forest_seed = static_cast<std::uint64_t>(1 + (i / kPoses) % 3);
    const Forest forest = generate_forest(spec, out.forest_seed);
    const double s = static_cast<double>(i % kPoses) / (kPoses - 1);
    Eigen::Vector3d p_WB = forest.mission.start + s * (forest.mission.goal - forest.mission.start);
    p_WB.z() = forest.geometry.ground.height(p_WB.x(), p_WB.y()) + 1.0;
    const EmbreeDevice device;
    const EmbreeScene scene(forest.geometry, device);
    DepthCameraSpec cam_spec;
    cam_spec.intrinsics = config.intrinsics;
    DepthCamera camera(cam_spec);
    Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
    X_WB.translation() = p_WB;
    out.depth = camera.render(scene, X_WB, 0);
    out.X_WC = camera.camera_pose(X_WB);
    return out;
  }
  const ForestSpec spec = ForestSpec::preset(config.forest.preset);
  out.forest_seed = derive_seed({config.seed, tag, idx, kForest});
  const GroundTruth truth(generate_forest(spec, out.forest_seed).geometry);
  Rng rng(derive_seed({config.seed, tag, idx, kPose}));
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
  bool ok = false;
  for (int attempt = 0; attempt < 10000 && !ok; ++attempt) {
    const double x = rng.uniform(config.forest.x_min, config.forest.x_max);
    const double y = rng.uniform(-config.forest.y_half, config.forest.y_half);
    p_WB = Eigen::Vector3d(x, y, truth.geometry().ground.height(x, y) + config.forest.body_height);
    ok = truth.clearance(p_WB) >= config.forest.min_clearance;
  }
  if (!ok) throw std::runtime_error("make_check_scene: no pose with the required clearance in forest scene " +
                                    std::to_string(index));
  const EmbreeDevice device;
  const EmbreeScene scene(truth.geometry(), device);
  DepthCameraSpec cam_spec;
  cam_spec.intrinsics = config.intrinsics;
  DepthCamera camera(cam_spec);
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  // body x along world +x, z up
  X_WB.translation() = p_WB;
  out.depth = camera.render(scene, X_WB, derive_seed({config.seed, tag, idx, kFrameNoise}));
  out.X_WC = camera.camera_pose(X_WB);
  return out;
}

// ---------------------------------------------------------------------------
// The tests

TimingCheckResult run_timing_check(CheckSceneSource source, const MonteCarloCheckConfig& config) {
  config.validate();
  TimingCheckResult r;
  r.source = source;
  r.trajectories_per_scene = config.timing_trajectories;
  CollisionCheckerConfig cc = config.collision;
  cc.pyramid_time_budget_s = config.timing_pyramid_time_s;
  PyramidCollisionChecker checker(cc);
  for (int i = 0; i < config.scenes; ++i) {
    const CheckScene scene = make_check_scene(source, config, i);
    Rng rng(derive_seed({config.seed, source_tag(source), static_cast<std::uint64_t>(i), kTiming}));
    const CheckInitialState state = draw_check_state(config.trajectories, rng);
    const std::vector<Trajectory> trajs =
        draw_check_trajectories(config.trajectories, config.intrinsics, state, config.timing_trajectories, rng);
    checker.reset(scene.depth, config.intrinsics);
    int free = 0;
    const Clock::time_point t0 = Clock::now();
    for (const Trajectory& t : trajs) free += checker.is_collision_free(t) ? 1 : 0;
    const double total = std::chrono::duration<double>(Clock::now() - t0).count();
    const double check = std::max(0.0, total - checker.stats().inflation_time_s);
    r.ns_per_check.push_back(1e9 * check / static_cast<double>(trajs.size()));
    r.pyramids.push_back(checker.stats().pyramids_built);
    r.free_fraction.push_back(static_cast<double>(free) / static_cast<double>(trajs.size()));
  }
  return r;
}

nlohmann::json to_json(const TimingCheckResult& r) {
  nlohmann::json j;
  j["source"] = to_string(r.source);
  j["scenes"] = r.ns_per_check.size();
  j["trajectories_per_scene"] = r.trajectories_per_scene;
  j["ns_per_check"] = to_json(sample_stats(r.ns_per_check));
  j["pyramids_per_scene"] = to_json(sample_stats(r.pyramids));
  j["free_fraction"] = to_json(sample_stats(r.free_fraction));
  j["per_scene"] = {{"ns_per_check", r.ns_per_check}, {"pyramids", r.pyramids}, {"free_fraction", r.free_fraction}};
  return j;
}

BudgetCheckResult run_budget_check(CheckSceneSource source, const MonteCarloCheckConfig& config) {
  config.validate();
  BudgetCheckResult r;
  r.source = source;
  r.budgets_s = config.budgets_s;
  const std::size_t nb = config.budgets_s.size();
  r.candidates.assign(nb, {});
  r.pyramids.assign(nb, {});
  r.found.assign(nb, 0);
  std::vector<std::unique_ptr<Planner>> planners;
  for (double b : config.budgets_s) {
    PlannerConfig pc;
    const CheckTrajectoryDistribution& d = config.trajectories;
    pc.sampler = d.fov_margin == 0.0 ? "full-fov" : "fov-margin";
    pc.sampler_params = StrategyParams{{"d_min", d.endpoints.d_min},
                                       {"d_max", d.endpoints.d_max},
                                       {"T_min", d.endpoints.T_min},
                                       {"T_max", d.endpoints.T_max}};
    if (d.fov_margin != 0.0) pc.sampler_params.set("margin", d.fov_margin);
    pc.utility = "exploration";  // the original: fastest progress along z_C
    pc.input_limits = config.input_limits;
    pc.velocity_limit.enabled = false;  // the original has no velocity check
    pc.collision = config.collision;
    pc.budget.max_candidates = -1;
    pc.budget.max_time_s = b;
    pc.measure_stage_times = false;
    planners.push_back(std::make_unique<Planner>(pc));
  }
  for (int i = 0; i < config.scenes; ++i) {
    const CheckScene scene = make_check_scene(source, config, i);
    const auto idx = static_cast<std::uint64_t>(i);
    Rng rng(derive_seed({config.seed, source_tag(source), idx, kBudget}));
    const CheckInitialState state = draw_check_state(config.trajectories, rng);
    PlannerInput in;
    in.depth = &scene.depth;
    in.intrinsics = config.intrinsics;
    in.v0_C = state.v0_C;
    in.a0_C = state.a0_C;
    in.goal_C = Eigen::Vector3d(0.0, 0.0, 100.0);  // exploration direction z_C
    // One candidate sequence per scene (as the original's seeded generator):
    // a longer budget evaluates a longer prefix of the same candidates.
    in.seed = derive_seed({config.seed, source_tag(source), idx, kPlannerSeed});
    for (std::size_t k = 0; k < nb; ++k) {
      const PlanResult res = planners[k]->plan(in);
      r.candidates[k].push_back(res.candidates);
      r.pyramids[k].push_back(res.pyramids_built);
      r.found[k] += res.found() ? 1 : 0;
    }
  }
  return r;
}

nlohmann::json to_json(const BudgetCheckResult& r) {
  nlohmann::json j;
  j["source"] = to_string(r.source);
  j["scenes"] = r.candidates.empty() ? 0 : r.candidates.front().size();
  j["budgets_s"] = r.budgets_s;
  nlohmann::json per = nlohmann::json::array();
  std::vector<double> means, medians;
  for (std::size_t k = 0; k < r.budgets_s.size(); ++k) {
    const SampleStats c = sample_stats(r.candidates[k]);
    means.push_back(c.mean);
    medians.push_back(c.median);
    per.push_back({{"budget_s", r.budgets_s[k]},
                   {"candidates", to_json(c)},
                   {"pyramids", to_json(sample_stats(r.pyramids[k]))},
                   {"scenes_with_trajectory", r.found[k]}});
  }
  j["candidates_mean"] = means;
  j["candidates_median"] = medians;
  j["per_budget"] = per;
  return j;
}

double ConservativenessTally::share_of_free_called_collision() const {
  return truly_free > 0 ? static_cast<double>(free_called_collision) / static_cast<double>(truly_free) : 0.0;
}

double ConservativenessTally::share_of_called_collision_truly_free() const {
  const long called = free_called_collision + collision_called_collision;
  return called > 0 ? static_cast<double>(free_called_collision) / static_cast<double>(called) : 0.0;
}

ConservativenessCheckResult run_conservativeness_check(CheckSceneSource source, const MonteCarloCheckConfig& config) {
  config.validate();
  ConservativenessCheckResult r;
  r.source = source;
  r.trajectories_per_scene = config.conservativeness_trajectories;
  r.scenes = config.scenes;
  const CollisionCheckerConfig& base = config.collision;
  // The checker keeps its pyramids this many pixels inside the image; the
  // brute force's field of view is the same area.
  const double margin_u = std::ceil(config.intrinsics.fx * base.fov_clearance / base.min_check_distance);
  const double margin_v = std::ceil(config.intrinsics.fy * base.fov_clearance / base.min_check_distance);
  std::vector<PyramidCollisionChecker> checkers;
  for (int cap : config.max_pyramids) {
    CollisionCheckerConfig c = base;
    c.max_pyramids = cap;
    checkers.emplace_back(c);
    ConservativenessCapResult cr;
    cr.max_pyramids = cap;
    r.caps.push_back(cr);
  }
  for (double budget : config.pyramid_time_budgets_s) {
    CollisionCheckerConfig c = base;
    c.max_pyramids = -1;
    c.pyramid_time_budget_s = budget;
    checkers.emplace_back(c);
    ConservativenessCapResult cr;
    cr.pyramid_time_budget_s = budget;
    r.caps.push_back(cr);
  }
  auto tally = [](ConservativenessTally& t, bool truly_free, bool called_free) {
    if (truly_free) ++t.truly_free;
    if (!called_free && truly_free) ++t.free_called_collision;
    if (!called_free && !truly_free) ++t.collision_called_collision;
    if (called_free && !truly_free) ++t.false_free;
  };
  for (int i = 0; i < config.scenes; ++i) {
    const CheckScene scene = make_check_scene(source, config, i);
    const DepthImageBruteForce brute(scene.depth, config.intrinsics, base.no_return);
    Rng rng(derive_seed({config.seed, source_tag(source), static_cast<std::uint64_t>(i), kConservativeness}));
    const CheckInitialState state = draw_check_state(config.trajectories, rng);
    const std::vector<Trajectory> trajs = draw_check_trajectories(
        config.trajectories, config.intrinsics, state, config.conservativeness_trajectories, rng);
    std::vector<DepthImageBruteForce::Verdict> verdicts;
    verdicts.reserve(trajs.size());
    for (const Trajectory& t : trajs)
      verdicts.push_back(
          brute.classify(t, base.planning_radius, base.min_check_distance, margin_u, margin_v,
                         config.brute_force_spacing));
    for (std::size_t c = 0; c < checkers.size(); ++c) {
      PyramidCollisionChecker& checker = checkers[c];
      ConservativenessCapResult& cr = r.caps[c];
      checker.reset(scene.depth, config.intrinsics);
      for (std::size_t j = 0; j < trajs.size(); ++j) {
        const bool called_free = checker.is_collision_free(trajs[j]);
        ++cr.trajectories;
        if (called_free) ++cr.called_free;
        tally(cr.points, verdicts[j].free(), called_free);
        tally(cr.occlusion, verdicts[j].free_occlusion_aware(), called_free);
        if (called_free && !verdicts[j].free() && r.false_free_examples.size() < 20)
          r.false_free_examples.push_back({i, static_cast<long>(j), cr.max_pyramids});
      }
      cr.pyramids.push_back(checker.stats().pyramids_built);
      const std::vector<Pyramid>& made = checker.pyramids();
      for (std::size_t a = 1; a < made.size(); ++a) {
        const Pyramid& P = made[a];
        const double area = static_cast<double>(P.right - P.left) * (P.bottom - P.top);
        for (std::size_t b = 0; b < a; ++b) {
          const Pyramid& Q = made[b];
          const double w = std::min(P.right, Q.right) - std::max(P.left, Q.left);
          const double h = std::min(P.bottom, Q.bottom) - std::max(P.top, Q.top);
          if (Q.depth >= P.depth && w > 0 && h > 0 && w * h >= 0.95 * area) {
            ++cr.near_duplicates;
            break;
          }
        }
      }
    }
  }
  return r;
}

namespace {
nlohmann::json to_json(const ConservativenessTally& t) {
  return {{"truly_free", t.truly_free},
          {"free_called_collision", t.free_called_collision},
          {"collision_called_collision", t.collision_called_collision},
          {"false_free", t.false_free},
          {"share_of_free_called_collision", t.share_of_free_called_collision()},
          {"share_of_called_collision_truly_free", t.share_of_called_collision_truly_free()}};
}
}  // namespace

nlohmann::json to_json(const ConservativenessCheckResult& r) {
  nlohmann::json j;
  j["source"] = to_string(r.source);
  j["scenes"] = r.scenes;
  j["trajectories_per_scene"] = r.trajectories_per_scene;
  nlohmann::json caps = nlohmann::json::array();
  long false_free = 0, false_free_occ = 0;
  for (const ConservativenessCapResult& c : r.caps) {
    false_free += c.points.false_free;
    false_free_occ += c.occlusion.false_free;
    caps.push_back({{"max_pyramids", c.max_pyramids},
                    {"pyramid_time_budget_s", c.pyramid_time_budget_s},
                    {"trajectories", c.trajectories},
                    {"called_free", c.called_free},
                    {"pyramids_per_scene", to_json(sample_stats(c.pyramids))},
                    {"near_duplicate_pyramids", c.near_duplicates},
                    {"points", to_json(c.points)},
                    {"occlusion", to_json(c.occlusion)}});
  }
  j["caps"] = caps;
  j["definitions"] = {
      {"points", "truly free: every sample beyond min_check_distance (<= brute_force_spacing apart) in the "
                 "checker's usable FOV and >= planning_radius from every observed depth point"},
      {"occlusion", "as points, and also >= planning_radius from the rays each observed point occludes"},
      {"share_of_free_called_collision", "free_called_collision / truly_free"},
      {"share_of_called_collision_truly_free",
       "free_called_collision / (free_called_collision + collision_called_collision), the original's metric"},
      {"false_free", "called free by the checker but not truly free (must be 0)"}};
  j["false_free_total"] = false_free;
  j["false_free_occlusion_total"] = false_free_occ;
  nlohmann::json ex = nlohmann::json::array();
  for (const auto& e : r.false_free_examples) ex.push_back({{"scene", e[0]}, {"trajectory", e[1]}, {"max_pyramids", e[2]}});
  j["false_free_examples"] = ex;
  return j;
}

nlohmann::json to_json(const MonteCarloCheckConfig& c) {
  const PinholeIntrinsics& K = c.intrinsics;
  const CollisionCheckerConfig& cc = c.collision;
  const CheckTrajectoryDistribution& d = c.trajectories;
  return {
      {"intrinsics",
       {{"width", K.width}, {"height", K.height}, {"fx", K.fx}, {"fy", K.fy}, {"cx", K.cx}, {"cy", K.cy},
        {"min_range", K.min_range}, {"max_range", K.max_range}}},
      {"collision",
       {{"planning_radius", cc.planning_radius},
        {"min_check_distance", cc.min_check_distance},
        {"no_return", cc.no_return == NoReturnPolicy::kFreeToMaxRange ? "free" : "occupied"},
        {"pixel_buffer", cc.pixel_buffer},
        {"fov_clearance", cc.fov_clearance},
        {"max_steps", cc.max_steps},
        {"near_duplicate_share", cc.near_duplicate_share}}},
      {"trajectories",
       {{"v_lateral", d.v_lateral}, {"v_forward_max", d.v_forward_max}, {"a_lateral_on_y_C", d.a_lateral},
        {"fov_margin", d.fov_margin}, {"d_min", d.endpoints.d_min}, {"d_max", d.endpoints.d_max},
        {"T_min", d.endpoints.T_min}, {"T_max", d.endpoints.T_max}}},
      {"synthetic",
       {{"obstacles", c.synthetic.obstacles}, {"width", c.synthetic.width}, {"depth_min", c.synthetic.depth_min},
        {"depth_max", c.synthetic.depth_max}, {"vertical", c.synthetic.vertical}, {"background", "65535 mm (the original's)"}}},
      {"forest",
       {{"preset", c.forest.preset}, {"body_height", c.forest.body_height}, {"x_min", c.forest.x_min},
        {"x_max", c.forest.x_max}, {"y_half", c.forest.y_half}, {"min_clearance", c.forest.min_clearance},
        {"camera", "DepthCamera default mount, noise off"}}},
      {"scenes", c.scenes},
      {"seed", c.seed},
      {"timing_trajectories", c.timing_trajectories},
      {"timing_pyramid_time_s", c.timing_pyramid_time_s},
      {"budgets_s", c.budgets_s},
      {"input_limits",
       {{"f_min", c.input_limits.f_min}, {"f_max", c.input_limits.f_max}, {"w_max", c.input_limits.w_max},
        {"min_section_time", c.input_limits.min_section_time}}},
      {"max_pyramids", c.max_pyramids},
      {"pyramid_time_budgets_s", c.pyramid_time_budgets_s},
      {"conservativeness_trajectories", c.conservativeness_trajectories},
      {"brute_force_spacing", c.brute_force_spacing},
  };
}

nlohmann::json check_reference(const std::string& test) {
  const char* what = "the original RAPPIDS code on this machine type, one core, its synthetic images at 640x480";
  if (test == "timing")
    return {{"source", what}, {"ns_per_check", 400.0}, {"pyramids_per_scene", 9.0}};
  if (test == "budget")
    return {{"source", what},
            {"scenes", 2000},
            {"budgets_s", {1.9e-3, 5.1e-3, 9.7e-3, 50e-3}},
            {"candidates_mean", {1340.0, 7580.0, 22650.0, 193000.0}}};
  if (test == "conservativeness")
    return {{"source", what},
            {"max_pyramids", {1, 5, 15}},
            {"share_of_free_called_collision", {0.073, 0.053, 0.043}},
            {"note",
             "given as the share of free trajectories called in collision; the original Benchmarker computes "
             "incorrect / (incorrect + correct in collision), our share_of_called_collision_truly_free"}};
  if (test == "far") {
    // Issue 12's table: verdicts free/free, unsafe miss, conservative,
    // collide/collide against occlusion-aware brute force, 54 forest-line
    // frames x 300 trajectories.
    auto row = [](const char* setting, int cap, long ff, long miss, long cons, long cc, double far, double pyr) {
      return nlohmann::json{{"setting", setting}, {"max_pyramids", cap}, {"free_free", ff}, {"unsafe_miss", miss},
                            {"conservative", cons}, {"collide_collide", cc}, {"far", far},
                            {"pyramids_per_frame", pyr}};
    };
    return {{"source", "the original RAPPIDS code and this checker before issue 12, same images and trajectories"},
            {"original",
             {row("A", -1, 3796, 6, 1215, 11183, 0.243, 35), row("A", 8, 2960, 3, 2051, 11186, 0.409, 7.3),
              row("B", -1, 1662, 15, 813, 13710, 0.329, 20), row("B", 8, 1434, 13, 1041, 13712, 0.421, 7.3)}},
            {"before_issue_12",
             {row("A", -1, 3708, 0, 1303, 11189, 0.260, 154), row("A", 8, 1102, 0, 3909, 11189, 0.780, 7.4),
              row("B", -1, 1540, 0, 935, 13725, 0.378, 70), row("B", 8, 537, 0, 1938, 13725, 0.783, 7.7)}},
            {"original_far_setting_A_caps_1_to_32", "0.77 -> 0.24"},
            {"timing_ns_per_trajectory_forest_A_1.81ms_budget", {{"original", "632-671"}, {"before_issue_12", "251-269"}}}};
  }
  throw std::invalid_argument("check_reference: unknown test '" + test + "' (timing, budget, conservativeness, far)");
}

}  // namespace rappids
