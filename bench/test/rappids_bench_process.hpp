#pragma once
// For tests that run the rappids-bench binary: where it and the shipped
// suites are, a fresh temporary directory per test process, and running the
// binary (non-blocking spawn, or blocking with stdout/stderr captured).
// RAPPIDS_TEST_BINARY_DIR / RAPPIDS_TEST_SOURCE_DIR come from CMake
// (rappids_add_test).
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace rappids::test_process {

inline const std::string kBinary = std::string(RAPPIDS_TEST_BINARY_DIR) + "/bench/rappids-bench";

/// bench/suites/<name>.yaml of the source tree.
inline std::string shipped_suite(const std::string& name) {
  return std::string(RAPPIDS_TEST_SOURCE_DIR) + "/bench/suites/" + name + ".yaml";
}

/// <tmp>/rappids_<prefix>_<pid>/<name>, removed if it exists (not created).
inline std::filesystem::path fresh_dir(const std::string& prefix, const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / ("rappids_" + prefix + "_" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(d);
  return d;
}

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Starts `argv` (argv[0] the program); stdout / stderr go to the given
/// files if not empty. The pid, or -1 if it could not be started.
inline pid_t spawn(const std::vector<std::string>& argv, const std::string& out_path = "",
                   const std::string& err_path = "") {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (!out_path.empty())
    posix_spawn_file_actions_addopen(&actions, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (!err_path.empty())
    posix_spawn_file_actions_addopen(&actions, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

/// Waits for `pid`: its exit code, 128 + signal if killed, -1 if pid < 0.
inline int wait_exit_code(pid_t pid) {
  if (pid < 0) return -1;
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// Runs rappids-bench with `args` to the end (output not captured).
inline int run(const std::vector<std::string>& args) {
  std::vector<std::string> all{kBinary};
  all.insert(all.end(), args.begin(), args.end());
  return wait_exit_code(spawn(all));
}

struct Captured {
  int code = -1;
  std::string out, err;
};

/// Runs rappids-bench with `args` to the end, capturing stdout and stderr
/// through files in `log_dir` (created).
inline Captured run_captured(const std::vector<std::string>& args, const std::filesystem::path& log_dir) {
  std::filesystem::create_directories(log_dir);
  const std::string out_path = (log_dir / "out").string(), err_path = (log_dir / "err").string();
  std::vector<std::string> all{kBinary};
  all.insert(all.end(), args.begin(), args.end());
  Captured r;
  r.code = wait_exit_code(spawn(all, out_path, err_path));
  r.out = read_text(out_path);
  r.err = read_text(err_path);
  return r;
}

}  // namespace rappids::test_process
