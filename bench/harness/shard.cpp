#include "bench/harness/shard.hpp"

#include <stdexcept>

#include "scenes/check.hpp"

namespace rappids {

void ShardSpec::validate() const {
  check::at_least("ShardSpec.count", count, 1);  // N of K/N
  check::in_range("ShardSpec.index", index, 1, count);  // K of K/N
}

ShardSpec ShardSpec::parse(const std::string& text) {
  const auto slash = text.find('/');
  auto fail = [&] { throw std::invalid_argument("--shard expects K/N (e.g. 1/4), got '" + text + "'"); };
  if (slash == std::string::npos || slash == 0 || slash + 1 == text.size()) fail();
  ShardSpec s;
  try {
    std::size_t used = 0;
    s.index = std::stoi(text.substr(0, slash), &used);
    if (used != slash) fail();
    const std::string n = text.substr(slash + 1);
    s.count = std::stoi(n, &used);
    if (used != n.size()) fail();
  } catch (const std::logic_error&) {
    fail();
  }
  s.validate();
  return s;
}

}  // namespace rappids
