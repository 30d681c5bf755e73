#include "bench/cli/commands.hpp"

#include <stdexcept>

namespace rappids::cli {

void add_render_command(CLI::App& app) {
  auto* sub = app.add_subcommand("render", "(not yet implemented)");
  sub->callback([] { throw std::runtime_error("render: not yet implemented"); });
}

}  // namespace rappids::cli
