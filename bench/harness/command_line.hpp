#pragma once
// The command line as provenance records it (bench/harness/provenance.hpp):
// paths inside the source tree written relative to it, so that two
// checkouts on two machines record the same command.
#include <filesystem>
#include <string>
#include <vector>

namespace rappids {

/// `args` joined by spaces (args[0] is the program's name, kept as given),
/// where an argument, or the VALUE of an --option=VALUE argument, that names
/// a path inside the source tree `root` is rewritten relative to `root`
/// ("." for the root itself):
///   - an absolute path, inside `root`;
///   - a relative path, resolved against the working directory `cwd`, when
///     it exists there and holds a '/' or a '.' (a file name, never a bare
///     word such as a subcommand), or holds a '/' and its parent directory
///     exists (a new output directory); so a shard "1/2", a number or a
///     name is left alone.
/// Everything else stays as typed, including absolute paths outside `root`
/// (they have no repository-relative form). Symbolic links are resolved as
/// far as the paths exist (weakly_canonical), on `root` and `cwd` too.
std::string repository_relative_command_line(const std::vector<std::string>& args, const std::filesystem::path& root,
                                             const std::filesystem::path& cwd);

/// The same for this process: `program`, then argv[1..argc), this build's
/// source tree and the current working directory.
std::string repository_relative_command_line(const std::string& program, int argc, const char* const* argv);

}  // namespace rappids
