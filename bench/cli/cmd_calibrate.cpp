// `rappids-bench calibrate SUITE --out PROFILE.json`: fits a platform
// profile (planners/cost_model.hpp) on this machine from the planner's
// operation counts and measured thread CPU time per frame over the suite's
// episodes (flown one after another on this thread), and writes it with
// provenance and the fit's accuracy. With --check PROFILE.json it fits
// nothing and reports how well that profile models this machine on the suite.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "bench/cli/commands.hpp"
#include "bench/harness/cost_calibration.hpp"
#include "bench/harness/platform_profile_json.hpp"
#include "bench/harness/provenance.hpp"
#include "bench/harness/suite.hpp"
#include "bench/harness/suite_episode.hpp"

namespace rappids::cli {
namespace {

struct CalibrateOptions {
  std::string suite;
  std::string out;
  std::string name = "reference";
  std::string check;
  std::uint64_t seeds = 0;  ///< scene seeds per set used (0: all)
  std::string samples;      ///< CSV of every frame's counts and measured time (empty: none)
  std::string command_line;
};

nlohmann::json accuracy_json(const ModelAccuracy& a) {
  return {{"frames", a.frames},           {"median_ratio", a.median_ratio},
          {"p10_ratio", a.p10_ratio},     {"p90_ratio", a.p90_ratio},
          {"median_abs_error", a.median_abs_error}, {"p90_abs_error", a.p90_abs_error},
          {"total_ratio", a.total_ratio}};
}

std::string accuracy_text(const ModelAccuracy& a) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "%zu frames: modelled/measured median %.3f (p10 %.3f, p90 %.3f), |error| median %.1f %%, p90 %.1f %%, "
                "total %.3f",
                a.frames, a.median_ratio, a.p10_ratio, a.p90_ratio, 100 * a.median_abs_error, 100 * a.p90_abs_error,
                a.total_ratio);
  return buf;
}

void run_calibrate(const CalibrateOptions& o) {
  if (o.out.empty() == o.check.empty()) throw std::invalid_argument("calibrate: give exactly one of --out and --check");
  const StrategyRegistry registry = make_builtin_strategy_registry();
  const Suite suite = load_suite(o.suite, registry);
  std::optional<PlatformProfile> checked;
  if (!o.check.empty()) checked = load_platform_profile(o.check);
  CostSampleCollector collector;
  std::size_t episodes = 0;
  for (const SuiteEpisode& e : suite.episodes()) {
    const SuiteSceneSet& set = suite.scene_sets[e.scene_set_index];
    if (o.seeds > 0 && e.scene_seed >= set.first_seed + o.seeds) continue;
    run_suite_episode(suite, e, registry, false, {&collector});
    ++episodes;
    std::cerr << "\rcalibrate: " << episodes << " episodes, " << collector.samples().size() << " frames" << std::flush;
  }
  std::cerr << "\n";
  if (!o.samples.empty()) write_cost_samples_csv(o.samples, collector.samples());
  if (checked) {
    const ModelAccuracy a = model_accuracy(collector.samples(), *checked);
    std::cout << "calibrate --check " << checked->name << " on " << suite.name << " (" << episodes
              << " episodes): " << accuracy_text(a) << "\n";
    return;
  }
  const nlohmann::json prov = provenance(o.command_line);
  std::ostringstream text;
  text << "fitted by `" << o.command_line << "` on " << prov.value("cpu_model", cpu_model()) << " ("
       << host_name() << "), " << utc_now_iso8601() << ", git " << prov.value("git_commit", std::string("?"))
       << ": non-negative least squares of modelled/measured planner thread CPU time = 1 over " << collector.samples().size()
       << " planned frames of suite " << suite.name << " (" << episodes << " episodes)";
  const PlatformProfile p = fit_profile(collector.samples(), o.name, text.str());
  const ModelAccuracy a = model_accuracy(collector.samples(), p);
  nlohmann::json j = to_json(p);
  j["fit"] = {{"suite", suite.name},
              {"suite_source", suite.source},
              {"episodes", episodes},
              {"seeds_per_set", o.seeds},
              {"accuracy_on_fit_frames", accuracy_json(a)},
              {"provenance", prov}};
  write_text_file_atomic(o.out, j.dump(2) + "\n");
  std::cout << "calibrate: wrote " << o.out << "; on the fitted frames " << accuracy_text(a) << "\n";
}

}  // namespace

void add_calibrate_command(CLI::App& app, const std::string& command_line) {
  auto o = std::make_shared<CalibrateOptions>();
  auto* sub = app.add_subcommand(
      "calibrate", "fit a platform profile (seconds per planner operation) on this machine, or --check one");
  sub->add_option("suite", o->suite, "suite whose episodes give the frames (YAML), e.g. bench/suites/smoke.yaml")
      ->required();
  sub->add_option("--out", o->out, "profile to write (JSON)");
  sub->add_option("--name", o->name, "the profile's name")->capture_default_str()->check(kNotEmpty);
  sub->add_option("--check", o->check, "a profile to evaluate instead of fitting (JSON)");
  sub->add_option("--samples", o->samples,
                  "also write every planned frame's operation counts and measured CPU time (CSV)");
  sub->add_option("--seeds", o->seeds, "use only the first N scene seeds of each set (0: all)")->capture_default_str();
  sub->callback([o, &command_line] {
    o->command_line = command_line;
    run_calibrate(*o);
  });
}

}  // namespace rappids::cli
