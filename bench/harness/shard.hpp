#pragma once
// --shard K/N: a deterministic 1/N of a run's episodes.
#include <cstddef>
#include <string>

namespace rappids {

/// Shard K of N (1-based): job i belongs to it when i % N == K - 1, over the
/// run's deterministic job enumeration. The default (1/1) is everything.
struct ShardSpec {
  int index = 1;  ///< K, 1..count
  int count = 1;  ///< N >= 1

  /// Parses "K/N"; throws std::invalid_argument naming the text.
  static ShardSpec parse(const std::string& text);
  void validate() const;
  bool contains(std::size_t job_index) const {
    return job_index % static_cast<std::size_t>(count) == static_cast<std::size_t>(index - 1);
  }
  std::string to_string() const { return std::to_string(index) + "/" + std::to_string(count); }
};

}  // namespace rappids
