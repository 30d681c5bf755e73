#include "metrics/file_write.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace rappids {
namespace {

namespace fs = std::filesystem;

/// Closes a descriptor on scope exit.
struct FdCloser {
  int fd = -1;
  ~FdCloser() {
    if (fd >= 0) ::close(fd);
  }
};

fs::path directory_of(const fs::path& path) {
  const fs::path parent = path.parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

}  // namespace

std::runtime_error file_error(const std::string& what, const fs::path& path) {
  return std::runtime_error(what + " '" + path.string() + "': " + std::strerror(errno));
}

void write_all(int fd, std::string_view data, const fs::path& path, const WriteFunction& write) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = write ? write(fd, data.data() + done, data.size() - done)
                            : ::write(fd, data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw file_error("cannot write", path);
    }
    if (n == 0) {
      errno = EIO;
      throw file_error("cannot write (no progress)", path);
    }
    done += static_cast<std::size_t>(n);
  }
}

void write_file_atomic(const fs::path& path, std::string_view text, const WriteFunction& write) {
  const fs::path tmp = path.string() + ".tmp." + std::to_string(::getpid());
  FdCloser file;
  bool named = false;  // the data is in `tmp` (fallback) rather than an unnamed file
  file.fd = ::open(directory_of(path).c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0644);
  if (file.fd < 0) {
    if (errno != EOPNOTSUPP && errno != EISDIR && errno != EINVAL)
      throw file_error("cannot create a file in the directory of", path);
    file.fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (file.fd < 0) throw file_error("cannot open for writing", tmp);
    named = true;
  }
  const auto remove_tmp = [&] {
    if (named) ::unlink(tmp.c_str());
  };
  try {
    write_all(file.fd, text, path, write);
    if (::fdatasync(file.fd) != 0) throw file_error("cannot sync", path);
    if (!named) {
      // Give the unnamed file a name; a stale name of a killed run with the
      // same pid is replaced.
      const std::string proc = "/proc/self/fd/" + std::to_string(file.fd);
      ::unlink(tmp.c_str());
      if (::linkat(AT_FDCWD, proc.c_str(), AT_FDCWD, tmp.c_str(), AT_SYMLINK_FOLLOW) != 0)
        throw file_error("cannot link the written file to", tmp);
      named = true;
    }
    if (::rename(tmp.c_str(), path.c_str()) != 0) throw file_error("cannot rename '" + tmp.string() + "' to", path);
  } catch (...) {
    const int saved = errno;
    remove_tmp();
    errno = saved;
    throw;
  }
}

}  // namespace rappids
