#include "scenes/scene_set.hpp"

#include <limits>
#include <stdexcept>

#include "scenes/forest_generator.hpp"

namespace rappids {

SceneSet::SceneSet(std::vector<SceneFamily> families, std::uint64_t first_seed, std::uint64_t count)
    : families_(std::move(families)), first_seed_(first_seed), count_(count) {
  if (families_.empty()) throw std::invalid_argument("SceneSet: no families");
  if (count_ == 0) throw std::invalid_argument("SceneSet: count must be > 0");
  if (first_seed_ > std::numeric_limits<std::uint64_t>::max() - (count_ - 1))
    throw std::invalid_argument("SceneSet: first_seed + count overflows 64 bits");
  if (count_ > std::numeric_limits<std::size_t>::max() / families_.size())
    throw std::invalid_argument("SceneSet: too many scenes");
  for (std::size_t f = 0; f < families_.size(); ++f) {
    const auto& name = families_[f].name;
    if (name.empty()) throw std::invalid_argument("SceneSet: family " + std::to_string(f) + " has an empty name");
    for (std::size_t g = 0; g < f; ++g)
      if (families_[g].name == name) throw std::invalid_argument("SceneSet: duplicate family name '" + name + "'");
    try {
      families_[f].spec.validate();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("SceneSet family '" + name + "': " + e.what());
    }
  }
  size_ = families_.size() * static_cast<std::size_t>(count_);
}

SceneSet SceneSet::from_presets(const std::vector<std::string>& names, std::uint64_t first_seed, std::uint64_t count) {
  std::vector<SceneFamily> families;
  for (const auto& n : names) families.push_back({n, ForestSpec::preset(n)});
  return SceneSet(std::move(families), first_seed, count);
}

SceneId SceneSet::id(std::size_t i) const {
  if (i >= size_)
    throw std::out_of_range("SceneSet: index " + std::to_string(i) + " >= size " + std::to_string(size_));
  return {i / count_, first_seed_ + i % count_};
}

SceneRef SceneSet::at(std::size_t i) const {
  const SceneId sid = id(i);
  const auto& fam = families_[sid.family];
  return {sid, fam.name, fam.spec, sid.seed};
}

std::size_t SceneSet::index_of(const SceneId& sid) const {
  if (sid.family >= families_.size() || sid.seed < first_seed_ || sid.seed - first_seed_ >= count_)
    throw std::out_of_range("SceneSet: no scene (family " + std::to_string(sid.family) + ", seed " +
                            std::to_string(sid.seed) + ")");
  return sid.family * static_cast<std::size_t>(count_) + static_cast<std::size_t>(sid.seed - first_seed_);
}

Forest SceneSet::generate(std::size_t i) const {
  const SceneRef ref = at(i);
  return generate_forest(ref.spec, ref.seed);
}

}  // namespace rappids
