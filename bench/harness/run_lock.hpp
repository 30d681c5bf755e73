#pragma once
// An exclusive, OS-level lock on a run directory: flock(2) on "<dir>/.lock".
// The kernel releases it when the holder exits, however it exits (SIGKILL
// included), so a stale lock never blocks a later run, and two processes can
// never both write one run directory. The lock file holds the holder's pid
// (for the message of a refused process); it is left in place on release
// (removing it would race with a process about to lock it).
#include <filesystem>

namespace rappids {

/// Name of the lock file inside a run directory (reports and merges ignore it).
inline constexpr const char* kRunLockFile = ".lock";

class RunDirectoryLock {
 public:
  /// Creates `dir` if needed and locks it; throws std::runtime_error naming
  /// the directory (and the holder's pid) if another process holds it.
  explicit RunDirectoryLock(const std::filesystem::path& dir);
  ~RunDirectoryLock();
  RunDirectoryLock(const RunDirectoryLock&) = delete;
  RunDirectoryLock& operator=(const RunDirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace rappids
