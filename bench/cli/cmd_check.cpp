#include "bench/cli/commands.hpp"

#include <stdexcept>

namespace rappids::cli {

void add_check_command(CLI::App& app) {
  auto* sub = app.add_subcommand("check", "(not yet implemented)");
  sub->callback([] { throw std::runtime_error("check: not yet implemented"); });
}

}  // namespace rappids::cli
