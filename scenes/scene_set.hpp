#pragma once
// A scene set: named forest families times a seed range, enumerated
// deterministically and generated only on demand (a set of 10^4 scenes
// costs a few specs until a scene is used).
//
// Scene i (0 <= i < size()) is family i / count with seed
// first_seed + i % count: all seeds of family 0 first, then family 1, ...
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "scenes/forest.hpp"
#include "scenes/forest_spec.hpp"

namespace rappids {

/// A named ForestSpec, e.g. {"dense", ForestSpec::preset("dense")}.
struct SceneFamily {
  std::string name;
  ForestSpec spec;
};

/// Identity of one scene: family index within the set, and seed.
struct SceneId {
  std::size_t family = 0;
  std::uint64_t seed = 0;
  friend bool operator==(const SceneId&, const SceneId&) = default;
};

/// Everything needed to generate one scene.
struct SceneRef {
  SceneId id;
  std::string name;  ///< family name
  ForestSpec spec;
  std::uint64_t seed = 0;
};

class SceneSet {
 public:
  /// Throws std::invalid_argument for: no families, an empty or duplicate
  /// family name, an invalid spec (message names the family), count == 0,
  /// or first_seed + count overflowing 64 bits.
  SceneSet(std::vector<SceneFamily> families, std::uint64_t first_seed, std::uint64_t count);

  /// Families from ForestSpec::preset names, e.g. {"sparse", "dense"}.
  static SceneSet from_presets(const std::vector<std::string>& names, std::uint64_t first_seed, std::uint64_t count);

  std::size_t size() const { return size_; }
  const std::vector<SceneFamily>& families() const { return families_; }
  std::uint64_t first_seed() const { return first_seed_; }
  std::uint64_t seeds_per_family() const { return count_; }

  /// Scene i's identity / reference; std::out_of_range if i >= size().
  SceneId id(std::size_t i) const;
  SceneRef at(std::size_t i) const;
  /// Index of a scene by identity (inverse of id); std::out_of_range if absent.
  std::size_t index_of(const SceneId& id) const;
  /// Generates scene i (generate_forest(spec, seed)).
  Forest generate(std::size_t i) const;

 private:
  std::vector<SceneFamily> families_;
  std::uint64_t first_seed_ = 0;
  std::uint64_t count_ = 0;
  std::size_t size_ = 0;
};

}  // namespace rappids
