#pragma once
// Named planner strategies (candidate samplers and utilities) and their
// parameters. A registry is an ordinary object: make one with
// make_builtin_strategy_registry() and add your own strategies to it.
#include <functional>
#include <initializer_list>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace rappids {

class Sampler;
class Utility;

/// Parameters of one strategy: name -> value (SI units, documented by each
/// strategy). Keys the strategy does not know are an error.
class StrategyParams {
 public:
  StrategyParams() = default;
  StrategyParams(std::initializer_list<std::pair<const std::string, double>> values) : values_(values) {}
  StrategyParams& set(const std::string& key, double value) {
    values_[key] = value;
    return *this;
  }
  bool has(const std::string& key) const { return values_.count(key) != 0; }
  const std::map<std::string, double>& values() const { return values_; }
  bool operator==(const StrategyParams& o) const { return values_ == o.values_; }

 private:
  std::map<std::string, double> values_;
};

/// Reads a strategy's parameters: get() each known key with its default,
/// then finish(), which throws std::invalid_argument naming the strategy and
/// the first key that was never read.
class ParamReader {
 public:
  ParamReader(const StrategyParams& params, std::string strategy)
      : params_(params), strategy_(std::move(strategy)) {}
  double get(const std::string& key, double fallback);
  void finish() const;

 private:
  const StrategyParams& params_;
  std::string strategy_;
  std::set<std::string> known_;
};

using SamplerFactory = std::function<std::unique_ptr<Sampler>(const StrategyParams&)>;
using UtilityFactory = std::function<std::unique_ptr<Utility>(const StrategyParams&)>;

class StrategyRegistry {
 public:
  struct Names {
    std::vector<std::string> samplers;   ///< sorted
    std::vector<std::string> utilities;  ///< sorted
  };

  /// Throws std::invalid_argument if the name is empty or already taken.
  void register_sampler(const std::string& name, SamplerFactory factory);
  void register_utility(const std::string& name, UtilityFactory factory);

  /// Throws std::invalid_argument for an unknown name (listing the known
  /// ones) or bad parameters.
  std::unique_ptr<Sampler> make_sampler(const std::string& name, const StrategyParams& params = {}) const;
  std::unique_ptr<Utility> make_utility(const std::string& name, const StrategyParams& params = {}) const;

  Names names() const;

 private:
  std::map<std::string, SamplerFactory> samplers_;
  std::map<std::string, UtilityFactory> utilities_;
};

/// A registry holding the built-in strategies: samplers "full-fov" and
/// "fov-margin", utilities "exploration" and "goal-progress".
StrategyRegistry make_builtin_strategy_registry();

}  // namespace rappids
