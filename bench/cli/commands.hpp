#pragma once
// The subcommands of the `rappids-bench` executable. Each lives in its own
// cmd_<name>.cpp and registers itself on the top-level CLI11 app; the
// callback it installs does the work and throws on failure (main turns
// exceptions into a message on stderr and exit code 1).
#include <CLI/CLI.hpp>

namespace rappids::cli {

void add_scene_command(CLI::App& app);   // cmd_scene.cpp: export a scene and its map
void add_render_command(CLI::App& app);  // cmd_render.cpp: depth images of a scene
void add_check_command(CLI::App& app);   // cmd_check.cpp: the RAPPIDS Monte-Carlo tests

}  // namespace rappids::cli
