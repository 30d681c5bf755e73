#include "bench/harness/jsonl_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <string_view>

#include "metrics/record_lines.hpp"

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

void sort_jsonl_by_key(const std::filesystem::path& path, const WriteFunction& write) {
  struct Line {
    std::string text;
    std::size_t key_begin, key_size, number;
    std::string_view key() const { return std::string_view(text).substr(key_begin, key_size); }
  };
  std::vector<Line> lines;
  for_each_record_text(path, {}, [&](std::string_view text, std::string_view key, std::size_t number) {
    if (key.empty()) throw std::runtime_error(path.string() + ":" + std::to_string(number) + ": a record without a key");
    lines.push_back({std::string(text), static_cast<std::size_t>(key.data() - text.data()), key.size(), number});
  });
  std::vector<std::size_t> order(lines.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return lines[a].key() < lines[b].key(); });
  std::size_t bytes = 0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const Line& l = lines[order[k]];
    if (k > 0 && l.key() == lines[order[k - 1]].key()) {
      const std::size_t a = std::min(l.number, lines[order[k - 1]].number), b = std::max(l.number, lines[order[k - 1]].number);
      throw std::runtime_error(path.string() + ":" + std::to_string(b) + ": key '" + std::string(l.key()) +
                               "' again (first at line " + std::to_string(a) + ")");
    }
    bytes += l.text.size() + 1;
  }
  std::string text;
  text.reserve(bytes);
  for (const std::size_t i : order) {
    text += lines[i].text;
    text.push_back('\n');
    std::string().swap(lines[i].text);  // the copy holds it now
  }
  write_file_atomic(path, text, write);
}

}  // namespace rappids
