// rappids-bench: the harness's command-line entry point.
#include <exception>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "bench/cli/commands.hpp"
#include "bench/harness/command_line.hpp"

int main(int argc, char** argv) {
  CLI::App app{"rappids-bench: batch benchmark harness for the RAPPIDS planner in procedural forests"};
  app.require_subcommand(1);
  // Recorded in every result's provenance: "rappids-bench", then the
  // arguments, paths inside the source tree relative to it.
  const std::string command_line = rappids::repository_relative_command_line("rappids-bench", argc, argv);
  rappids::cli::add_scene_command(app, command_line);
  rappids::cli::add_render_command(app, command_line);
  rappids::cli::add_check_command(app, command_line);
  rappids::cli::add_fly_command(app, command_line);
  rappids::cli::add_run_commands(app, command_line);
  rappids::cli::add_replay_command(app, command_line);
  rappids::cli::add_gallery_command(app, command_line);
  rappids::cli::add_difficulty_command(app, command_line);
  rappids::cli::add_calibrate_command(app, command_line);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "rappids-bench: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
