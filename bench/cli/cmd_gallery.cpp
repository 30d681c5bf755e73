// `rappids-bench gallery RUN_DIR --out DIR [--per-cause K] [--suite FILE]`:
// the failure gallery of a run. Picks up to K representative failures per
// (variant, cause) from the run's records (rule: bench/harness/gallery_selection.hpp),
// re-flies each exactly as `run` flew it (run_suite_episode, the code path
// `replay` uses) with a CertificateRecorder attached, and writes what a plot
// needs (scripts/plot_gallery.py; scripts/gallery draws them and writes index.md):
//
//   DIR/gallery.json          the run, K, the rule, every cell (variant, end,
//                             cause, count, chosen keys) and the episodes written
//   DIR/<stem>.json           one per chosen episode (stem: key with '/' -> "__"):
//     key, variant, scene_set, end, cause, end_time_s, record (the replayed
//     record without frames: the recorded one where replay.match says they
//     compare equal, with causes even for v1 recordings), replay {match,
//     difference} (comparable_views, as replay --compare), density (null
//     for a mesh scene set), forest (forest_json: a mesh scene's triangles
//     too), physical_radius_m, path_W [[t, x, y, z]] (true body
//     path, every 20 ms, ending at the contact), contact (null or {t_s, body_W,
//     surface_W}), tracked (null or {frame, t0_s, duration_s, body_W [[t, x, y, z]]}:
//     the body trajectory tracked at the end), frame (null or the frame shown:
//     the one whose plan was tracked at the end (certified: true) or else the
//     last frame taken (certified: false): index, t_s, image_t_s, depth_png,
//     intrinsics, min_check_distance, planning_radius, camera_W {p, R} (the
//     true pose it was rendered at), trajectory_px [[tau, u, v, z]] (the
//     planned camera trajectory projected into it; u, v null behind the
//     camera), contact_px (null or {u, v, z, outside_px}: the contact's
//     surface point projected as the classifier does))
//   DIR/<stem>.depth.png      that frame's depth image (16-bit, mm; 0 = no return)
//
// The suite is read from the file run.json names (its "source"), or --suite;
// it must resolve to the run's suite (as replay --compare requires).
// Exit codes: 0 written, every replay equal to its record; 1 written, but some
// replay differs from its record (named on stdout; the gallery then shows the
// replayed flight); 2 a usage or input error (nothing written) or an output
// that cannot be written.
#include <omp.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/cli/commands.hpp"
#include "bench/harness/certificate_recorder.hpp"
#include "bench/harness/episode_file.hpp"
#include "bench/harness/gallery_selection.hpp"
#include "bench/harness/provenance.hpp"
#include "bench/harness/replay.hpp"
#include "bench/harness/suite.hpp"
#include "bench/harness/suite_episode.hpp"
#include "bench/harness/suite_run.hpp"
#include "metrics/records.hpp"
#include "scenes/forest_generator.hpp"
#include "scenes/png_io.hpp"

namespace rappids::cli {
namespace {

namespace fs = std::filesystem;

struct GalleryCliOptions {
  std::string run_dir;
  std::string out;
  long long per_cause = 3;
  std::string suite;
  int threads = 0;
};

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct GalleryPlan {
  fs::path run_dir, out;
  Suite suite;
  std::vector<GalleryCell> cells;
  std::vector<SuiteEpisode> episodes;              ///< the chosen ones, in cell order
  std::map<std::string, nlohmann::json> recorded;  ///< key -> recorded record
};

GalleryPlan make_plan(const GalleryCliOptions& o, const StrategyRegistry& registry) {
  if (o.run_dir.empty()) throw InputError("a run directory is required");
  if (o.out.empty()) throw InputError("--out DIR is required");
  if (o.per_cause < 1) throw InputError("--per-cause must be >= 1, got " + std::to_string(o.per_cause));
  if (o.threads < 0) throw InputError("--threads must be >= 0, got " + std::to_string(o.threads));
  GalleryPlan plan;
  plan.run_dir = o.run_dir;
  plan.out = o.out;
  if (!fs::is_directory(plan.run_dir)) throw InputError("run directory " + o.run_dir + " does not exist or is not a directory");
  if (fs::exists(plan.out) && !fs::is_directory(plan.out))
    throw InputError("--out " + o.out + " exists and is not a directory");
  nlohmann::json run;
  try {
    run = read_run_json(plan.run_dir);
  } catch (const std::exception& e) {
    throw InputError(e.what());
  }
  if (!run.contains("suite") || !run["suite"].is_object())
    throw InputError(o.run_dir + "/run.json has no resolved suite");
  std::string suite_file = !o.suite.empty() ? o.suite : run["suite"].value("source", std::string());
  // A relative source is relative to where `run` was started: try the working
  // directory, then the run directory's parent (`run SUITE --out DIR` beside it).
  if (o.suite.empty() && !suite_file.empty() && fs::path(suite_file).is_relative() && !fs::is_regular_file(suite_file) &&
      fs::is_regular_file(fs::absolute(plan.run_dir).parent_path() / suite_file))
    suite_file = (fs::absolute(plan.run_dir).parent_path() / suite_file).string();
  if (suite_file.empty() || !fs::is_regular_file(suite_file))
    throw InputError("the run's suite file '" + suite_file + "' " +
                     (o.suite.empty() ? "(run.json suite.source) " : "") + "does not exist: give --suite FILE");
  try {
    plan.suite = load_suite(suite_file, registry);
  } catch (const std::exception& e) {
    throw InputError(e.what());
  }
  if (const auto d = suite_difference(run["suite"], plan.suite.to_json()))
    throw InputError(suite_file + " does not resolve to the suite of " + o.run_dir + ": first difference at suite" +
                     d->path + ": recorded " + short_json(d->a) + ", here " + short_json(d->b));
  const std::vector<SuiteEpisode> all = plan.suite.episodes();
  std::set<std::string> keys;
  for (const auto& e : all) keys.insert(e.key);
  try {
    plan.recorded = read_run_records(plan.run_dir, keys);
  } catch (const std::exception& e) {
    throw InputError(e.what());
  }
  std::vector<nlohmann::json> records;
  records.reserve(plan.recorded.size());
  for (const auto& [key, r] : plan.recorded) records.push_back(r);
  plan.cells = select_gallery_episodes(records, static_cast<std::size_t>(o.per_cause));
  std::map<std::string, const SuiteEpisode*> by_key;
  for (const auto& e : all) by_key.emplace(e.key, &e);
  for (const GalleryCell& c : plan.cells)
    for (const std::string& k : c.keys) plan.episodes.push_back(*by_key.at(k));
  return plan;
}

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

/// p_W in the camera at X_WC: {u, v, z, outside_px} (u, v null behind the camera).
nlohmann::json project(const PinholeIntrinsics& K, const Eigen::Isometry3d& X_WC, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d q = X_WC.inverse() * p_W;
  nlohmann::json j = {{"z", q.z()}, {"u", nullptr}, {"v", nullptr}, {"outside_px", nullptr}};
  if (q.z() > 0) {
    const double u = K.fx * q.x() / q.z() + K.cx, v = K.fy * q.y() / q.z() + K.cy;
    j["u"] = u;
    j["v"] = v;
    j["outside_px"] = std::max({0.0, -u, u - K.width, -v, v - K.height});
  }
  return j;
}

/// Samples of a trajectory every `dt` and at its end: [[t0 + tau, x, y, z]].
nlohmann::json sampled(const Trajectory& traj, double t0, double dt) {
  nlohmann::json out = nlohmann::json::array();
  const double T = traj.duration();
  const int n = std::max(1, static_cast<int>(std::ceil(T / dt)));
  for (int k = 0; k <= n; ++k) {
    const double tau = T * k / n;
    const Eigen::Vector3d p = traj.position(tau);
    out.push_back({t0 + tau, p.x(), p.y(), p.z()});
  }
  return out;
}

struct Flown {
  nlohmann::json record;  ///< replayed, JSON round trip, without frames
  std::unique_ptr<CertificateRecorder> recorder;
  std::string error;
};

nlohmann::json episode_document(const GalleryPlan& plan, const SuiteEpisode& e, const Flown& f,
                                const std::string& stem) {
  // The replayed record: equal to the recorded one where they compare
  // (replay.match), and with the end cause and its evidence even when the
  // recording predates them (schema v1).
  const nlohmann::json& recorded = f.record;
  const SuiteSceneSet& set = plan.suite.scene_sets[e.scene_set_index];
  const EpisodeConfig config = plan.suite.config_for(e.variant_index, e.scene_set_index);
  const PinholeIntrinsics& K = config.camera.intrinsics;
  const Forest forest = plan.suite.scene(e.scene_set_index, e.scene_seed);
  nlohmann::json doc;
  doc["key"] = e.key;
  doc["variant"] = plan.suite.variants[e.variant_index].name;
  doc["scene_set"] = set.name;
  doc["density"] = set.mesh ? nlohmann::json(nullptr) : nlohmann::json(set.spec.density);  // a mesh set has none
  for (const char* k : {"end", "cause", "end_time_s", "end_message"}) doc[k] = recorded.value(k, nlohmann::json());
  nlohmann::json rec = recorded;
  rec.erase("frames");
  doc["record"] = rec;
  doc["forest"] = forest_json(forest);
  doc["physical_radius_m"] = config.settings.physical_radius_m;
  doc["goal_W"] = vec(forest.mission.goal);
  doc["start_W"] = vec(forest.mission.start);
  doc["path_W"] = nlohmann::json::array();
  doc["contact"] = nullptr;
  doc["tracked"] = nullptr;
  doc["frame"] = nullptr;
  if (!f.recorder) return doc;
  const CertificateRecorder& r = *f.recorder;
  for (const auto& [t, p] : r.path()) doc["path_W"].push_back({t, p.x(), p.y(), p.z()});
  const nlohmann::json collision = recorded.value("collision", nlohmann::json());
  if (r.contact()) {
    Eigen::Vector3d surface = r.contact()->p_W;
    if (collision.is_object() && collision.value("contact_W", nlohmann::json()).is_array() &&
        collision["contact_W"][0].is_number())
      surface = Eigen::Vector3d(collision["contact_W"][0].get<double>(), collision["contact_W"][1].get<double>(),
                                collision["contact_W"][2].get<double>());
    doc["contact"] = {{"t_s", r.contact()->t_s}, {"body_W", vec(r.contact()->p_W)}, {"surface_W", vec(surface)}};
  }
  if (r.tracked()) {
    const TrackedTrajectory& t = *r.tracked();
    doc["tracked"] = {{"frame", t.frame_index ? nlohmann::json(*t.frame_index) : nlohmann::json(nullptr)},
                      {"t0_s", t.t0_s},
                      {"duration_s", t.body_W.duration()},
                      {"body_W", sampled(t.body_W, t.t0_s, 0.02)}};
  }
  const std::optional<CertifyingFrame>& shown = r.certificate() ? r.certificate() : r.last_frame();
  if (shown) {
    const CertifyingFrame& c = *shown;
    const bool certified = r.certificate().has_value();
    nlohmann::json fr = {{"index", c.frame_index},
                         {"certified", certified},
                         {"t_s", c.t_s},
                         {"image_t_s", c.image_t_s},
                         {"depth_png", stem + ".depth.png"},
                         {"intrinsics",
                          {{"width", K.width}, {"height", K.height}, {"fx", K.fx}, {"fy", K.fy}, {"cx", K.cx},
                           {"cy", K.cy}, {"max_range", K.max_range}}},
                         {"min_check_distance", config.planner.collision.min_check_distance},
                         {"planning_radius", config.planner.collision.planning_radius}};
    const Eigen::Matrix3d R = c.X_WC_render.linear();
    fr["camera_W"] = {{"p", vec(c.X_WC_render.translation())},
                      {"R", {vec(R.row(0).transpose()), vec(R.row(1).transpose()), vec(R.row(2).transpose())}}};
    nlohmann::json px = nlohmann::json::array();
    if (certified) {
      // The planned camera trajectory (in the planner's C) in the image rendered at the true pose.
      const Trajectory& cam = c.trajectory_C;
      const double T = cam.duration();
      const int n = std::max(1, static_cast<int>(std::ceil(T / 0.01)));
      for (int k = 0; k <= n; ++k) {
        const double tau = T * k / n;
        const nlohmann::json p = project(K, c.X_WC_render, c.X_WC_plan * cam.position(tau));
        px.push_back({tau, p["u"], p["v"], p["z"]});
      }
    }
    fr["trajectory_px"] = px;
    fr["contact_px"] = doc["contact"].is_null()
                           ? nlohmann::json(nullptr)
                           : project(K, c.X_WC_render,
                                     Eigen::Vector3d(doc["contact"]["surface_W"][0].get<double>(),
                                                     doc["contact"]["surface_W"][1].get<double>(),
                                                     doc["contact"]["surface_W"][2].get<double>()));
    doc["frame"] = std::move(fr);
  }
  return doc;
}

int run_gallery(const GalleryCliOptions& o, const std::string& command_line) {
  const StrategyRegistry registry = make_builtin_strategy_registry();
  GalleryPlan plan;
  try {
    plan = make_plan(o, registry);
  } catch (const std::exception& e) {
    std::cerr << "rappids-bench gallery: error: " << e.what() << "\n";
    return 2;
  }
  std::vector<Flown> flown(plan.episodes.size());
  const auto n = static_cast<std::ptrdiff_t>(plan.episodes.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(o.threads > 0 ? o.threads : omp_get_num_procs())
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const SuiteEpisode& e = plan.episodes[static_cast<std::size_t>(i)];
    Flown& f = flown[static_cast<std::size_t>(i)];
    f.recorder = std::make_unique<CertificateRecorder>();
    try {
      EpisodeOutput out = run_suite_episode(plan.suite, e, registry, false, {f.recorder.get()});
      f.record = to_json(out.record, FramesInJson::kOmit);
    } catch (const std::exception& ex) {
      f.record = suite_episode_error_record(plan.suite, e, ex.what());
      f.error = ex.what();
      f.recorder.reset();
    }
    f.record["key"] = e.key;
    f.record = nlohmann::json::parse(f.record.dump());
  }

  std::size_t diffs = 0;
  try {
    fs::create_directories(plan.out);
    nlohmann::json index = {{"provenance", provenance(command_line)},
                            {"run_dir", plan.run_dir.string()},
                            {"suite", plan.suite.name},
                            {"per_cause", o.per_cause},
                            {"selection_rule", "failures (end not reached/error) grouped by (variant, end, cause); "
                                               "in each cell sorted by (end_time_s, key), the lower median m = "
                                               "(n-1)/2 first, then m+1, m-1, m+2, m-2, ..."},
                            {"cells", nlohmann::json::array()},
                            {"episodes", nlohmann::json::array()}};
    for (const GalleryCell& c : plan.cells)
      index["cells"].push_back(
          {{"variant", c.variant}, {"end", c.end}, {"cause", c.cause}, {"count", c.count}, {"keys", c.keys}});
    for (std::size_t i = 0; i < plan.episodes.size(); ++i) {
      const SuiteEpisode& e = plan.episodes[i];
      const Flown& f = flown[i];
      const std::string stem = episode_file_stem(e.key);
      nlohmann::json doc = episode_document(plan, e, f, stem);
      auto [recorded, replayed] = comparable_views(plan.recorded.at(e.key), f.record);
      recorded.erase("frames");
      replayed.erase("frames");
      const auto d = first_difference(recorded, replayed);
      doc["replay"] = {{"match", !d.has_value()}};
      if (d) {
        ++diffs;
        doc["replay"]["difference"] = {{"path", d->path}, {"recorded", d->a ? *d->a : nullptr},
                                       {"replayed", d->b ? *d->b : nullptr}};
      }
      if (!f.error.empty()) doc["replay"]["error"] = f.error;
      if (f.recorder) {
        const auto& shown = f.recorder->certificate() ? f.recorder->certificate() : f.recorder->last_frame();
        if (shown) write_png_gray16((plan.out / (stem + ".depth.png")).string(), shown->image);
      }
      write_text_file_atomic((plan.out / (stem + ".json")).string(), doc.dump() + "\n");
      index["episodes"].push_back({{"key", e.key},
                                   {"variant", doc["variant"]},
                                   {"scene_set", doc["scene_set"]},
                                   {"end", doc["end"]},
                                   {"cause", doc["cause"]},
                                   {"file", stem + ".json"},
                                   {"replay_match", !d.has_value()}});
      std::cout << (d ? "DIFF  " : "wrote ") << e.key << " (" << doc["end"].get<std::string>() << ", "
                << doc.value("cause", nlohmann::json("unknown")).dump() << ")";
      if (d)
        std::cout << ": replay differs from the record at " << (d->path.empty() ? std::string("/") : d->path)
                  << ": recorded " << short_json(d->a) << ", replayed " << short_json(d->b);
      std::cout << "\n";
    }
    write_text_file_atomic((plan.out / "gallery.json").string(), index.dump(1) + "\n");
  } catch (const std::exception& e) {
    std::cerr << "rappids-bench gallery: error: " << e.what() << "\n";
    return 2;
  }
  std::cout << "gallery: " << plan.cells.size() << " (variant, cause) cells, " << plan.episodes.size()
            << " episodes -> " << (plan.out / "gallery.json").string();
  if (diffs) std::cout << "; " << diffs << " replays differ from their records";
  std::cout << "\n";
  return diffs > 0 ? 1 : 0;
}

}  // namespace

void add_gallery_command(CLI::App& app, const std::string& command_line) {
  auto o = std::make_shared<GalleryCliOptions>();
  auto* sub = app.add_subcommand(
      "gallery", "replay up to K representative failures per (variant, cause) of a run and write what "
                 "scripts/plot_gallery.py draws (scripts/gallery RUN_DIR OUT_DIR does both)");
  sub->add_option("run_dir", o->run_dir, "run directory (run.json + episodes.jsonl or episodes.jsonl.gz)");
  sub->add_option("--out", o->out, "output directory (required; created if missing; files overwritten)")
      ->check(kNotEmpty);
  sub->add_option("--per-cause", o->per_cause,
                  "episodes per (variant, cause): the median end time, then its neighbours "
                  "(rule: bench/harness/gallery_selection.hpp)")
      ->capture_default_str();
  sub->add_option("--suite", o->suite, "the run's suite file (default: the file run.json names)");
  sub->add_option("--threads", o->threads, "episodes in parallel; 0 = all cores")->capture_default_str();
  sub->callback([o, &command_line] {
    const int code = run_gallery(*o, command_line);
    if (code != 0) throw CLI::RuntimeError(code);
  });
}

}  // namespace rappids::cli
