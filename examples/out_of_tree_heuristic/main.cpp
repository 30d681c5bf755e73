// goal_window_suite SUITE OUT_DIR [THREADS]: runs a suite (e.g. the installed
// smoke.yaml) with one more variant, "paper+goal-window" (the paper's planner
// with the goal-window sampler), through the library's suite runner, as
// `rappids-bench run` does. The suite's own variants run unchanged, so their
// records equal those of `rappids-bench run SUITE`.
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>

#include "bench/harness/suite.hpp"
#include "bench/harness/suite_run.hpp"
#include "bench/harness/variant.hpp"
#include "goal_window_sampler.hpp"
#include "planners/strategy_registry.hpp"

int main(int argc, char** argv) {
  if (argc < 3 || argc > 4) {
    std::cerr << "usage: goal_window_suite SUITE OUT_DIR [THREADS]\n  e.g. goal_window_suite "
              << RAPPIDS_SUITES_DIR << "/smoke.yaml out\n";
    return 2;
  }
  try {
    // 1. The built-in strategies plus ours, under the name a suite uses.
    rappids::StrategyRegistry registry = rappids::make_builtin_strategy_registry();
    registry.register_sampler("goal-window", example::make_goal_window_sampler);

    // 2. The suite, validated against that registry, and our variant: the
    //    paper's planner with only the sampler changed (a suite file could
    //    name it the same way: {name: paper+goal-window, base: paper, sampler: goal-window}).
    rappids::Suite suite = rappids::load_suite(argv[1], registry);
    rappids::VariantSpec variant = rappids::paper_variant();
    variant.name = "paper+goal-window";
    variant.sampler = "goal-window";
    variant.sampler_params = rappids::StrategyParams{{"half_width", 0.2}};
    suite.variants.push_back(variant);
    suite.validate(registry);

    // 3. Run it like `rappids-bench run`: records, summary and tables in OUT_DIR.
    rappids::RunOptions options;
    options.out_dir = argv[2];
    options.threads = argc == 4 ? std::atoi(argv[3]) : 0;
    options.progress = false;
    options.command_line = std::string("goal_window_suite ") + argv[1] + " " + argv[2];
    const rappids::BatchStats s = rappids::run_suite(suite, registry, options);
    std::cout << "goal_window_suite: " << suite.name << ": " << s.ran << " episodes, " << s.errors << " errors -> "
              << options.out_dir.string() << "\n";
    return s.errors == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "goal_window_suite: error: " << e.what() << "\n";
    return 1;
  }
}
