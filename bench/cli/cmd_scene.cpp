#include "bench/cli/commands.hpp"

#include <stdexcept>

namespace rappids::cli {

void add_scene_command(CLI::App& app) {
  auto* sub = app.add_subcommand("scene", "(not yet implemented)");
  sub->callback([] { throw std::runtime_error("scene: not yet implemented"); });
}

}  // namespace rappids::cli
