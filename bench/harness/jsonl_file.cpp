#include "bench/harness/jsonl_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace rappids {
namespace {

std::runtime_error io_error(const std::string& what, const std::filesystem::path& path) {
  return file_error(what, path);
}

}  // namespace

JsonlAppender::JsonlAppender(const std::filesystem::path& path, WriteFunction write)
    : path_(path), write_(std::move(write)) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw io_error("cannot open for appending", path);
}

JsonlAppender::~JsonlAppender() {
  if (fd_ >= 0) ::close(fd_);
}

JsonlAppender::JsonlAppender(JsonlAppender&& other) noexcept
    : fd_(other.fd_), path_(std::move(other.path_)), write_(std::move(other.write_)) {
  other.fd_ = -1;
}

JsonlAppender& JsonlAppender::operator=(JsonlAppender&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    path_ = std::move(other.path_);
    write_ = std::move(other.write_);
    other.fd_ = -1;
  }
  return *this;
}

void JsonlAppender::append(const nlohmann::json& record) {
  std::string line = record.dump();
  line.push_back('\n');
  const off_t before = ::lseek(fd_, 0, SEEK_END);
  if (before < 0) throw io_error("cannot seek to the end of", path_);
  try {
    write_all(fd_, line, path_, write_);
    if (::fdatasync(fd_) != 0) throw io_error("cannot sync", path_);
  } catch (...) {
    const int saved = errno;
    if (::ftruncate(fd_, before) == 0) (void)::fdatasync(fd_);  // else: a torn line resume cuts off
    errno = saved;
    throw;
  }
}

void write_jsonl_atomic(const std::filesystem::path& path, const std::vector<nlohmann::json>& records,
                        const WriteFunction& write) {
  std::string text;
  for (const auto& r : records) {
    text += r.dump();
    text.push_back('\n');
  }
  write_file_atomic(path, text, write);
}

}  // namespace rappids
