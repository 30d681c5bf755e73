#include "bench/harness/command_line.hpp"

#include <system_error>

namespace rappids {

namespace fs = std::filesystem;

namespace {

fs::path canonical_as_far_as_exists(const fs::path& p) {
  std::error_code ec;
  fs::path c = fs::weakly_canonical(p, ec);
  return ec ? p.lexically_normal() : c;
}

/// `p` relative to `root` if it lies inside it (or is it), else empty.
fs::path inside(const fs::path& p, const fs::path& root) {
  const fs::path rel = p.lexically_relative(root);
  if (rel.empty() || *rel.begin() == "..") return {};
  return rel;
}

/// Whether a relative argument names a path under `cwd`: it exists and has
/// a '/' or a '.' (a file name, not a word such as the subcommand "run" that
/// a directory of that name would capture), or it has a '/' and its parent
/// directory exists (an output directory yet to be made).
bool names_a_path(const std::string& token, const fs::path& cwd) {
  const bool slash = token.find('/') != std::string::npos, dot = token.find('.') != std::string::npos;
  if (!slash && !dot) return false;
  std::error_code ec;
  const fs::path p = cwd / token;
  if (fs::exists(p, ec)) return true;
  return slash && fs::is_directory(p.parent_path(), ec);
}

std::string rewrite(const std::string& token, const fs::path& root, const fs::path& cwd) {
  if (token.empty()) return token;
  const fs::path typed(token);
  fs::path absolute;
  if (typed.is_absolute()) {
    absolute = typed;
  } else {
    if (!names_a_path(token, cwd)) return token;
    absolute = cwd / typed;
  }
  const fs::path rel = inside(canonical_as_far_as_exists(absolute), root);
  return rel.empty() ? token : rel.generic_string();
}

}  // namespace

std::string repository_relative_command_line(const std::vector<std::string>& args, const fs::path& root,
                                             const fs::path& cwd) {
  const fs::path r = canonical_as_far_as_exists(root), c = canonical_as_far_as_exists(cwd);
  std::string out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (i > 0) out += ' ';
    if (i == 0) {
      out += a;
    } else if (const auto eq = a.find('='); a.rfind("--", 0) == 0 && eq != std::string::npos) {
      out += a.substr(0, eq + 1) + rewrite(a.substr(eq + 1), r, c);
    } else if (a.rfind("-", 0) == 0) {
      out += a;  // an option name (a path never starts with '-' here)
    } else {
      out += rewrite(a, r, c);
    }
  }
  return out;
}

std::string repository_relative_command_line(const std::string& program, int argc, const char* const* argv) {
  std::vector<std::string> args{program};
  for (int i = 1; i < argc; ++i) args.emplace_back(argv[i]);
  std::error_code ec;
  const fs::path cwd = fs::current_path(ec);
  return repository_relative_command_line(args, RAPPIDS_SOURCE_DIR, ec ? fs::path("/") : cwd);
}

}  // namespace rappids
