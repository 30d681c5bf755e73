#pragma once
// Writing result files so that a reader never sees a half-written one and a
// failure always names the file and its cause (strerror).
//
// Every byte goes through a WriteFunction (::write unless one is given), so
// tests can inject faults: a failed or short write at any call.
//
// write_file_atomic writes into an unnamed file (O_TMPFILE) in the target's
// directory, then gives it a name and renames it over the target: a process
// killed while writing leaves nothing behind, not even a *.tmp file (only a
// kill in the microseconds between link and rename can leave
// "<name>.tmp.<pid>"). File systems without O_TMPFILE fall back to a named
// "<name>.tmp.<pid>" file that is removed on every error.
#include <sys/types.h>

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace rappids {

/// write(2)-compatible: returns the bytes written or -1 with errno set.
using WriteFunction = std::function<ssize_t(int fd, const void* data, std::size_t size)>;

/// Writes all of `data` to `fd` (retrying short writes and EINTR) through
/// `write` (::write if empty). Throws std::runtime_error
/// "cannot write '<path>': <cause>".
void write_all(int fd, std::string_view data, const std::filesystem::path& path, const WriteFunction& write = {});

/// Replaces the content of `path` by `text` atomically (see above) and syncs
/// it. Throws std::runtime_error naming the path and the cause; the old
/// content of `path`, if any, is then untouched.
void write_file_atomic(const std::filesystem::path& path, std::string_view text, const WriteFunction& write = {});

/// "<what> '<path>': <strerror(errno)>" as a std::runtime_error.
std::runtime_error file_error(const std::string& what, const std::filesystem::path& path);

}  // namespace rappids
