#include "bench/harness/shard.hpp"

#include <stdexcept>

namespace rappids {

void ShardSpec::validate() const {
  if (count < 1) throw std::invalid_argument("shard count N must be >= 1, got " + std::to_string(count));
  if (index < 1 || index > count)
    throw std::invalid_argument("shard index K must be in 1..N, got " + to_string());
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
