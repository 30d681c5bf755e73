#pragma once
// An episode observer that keeps the true body position after every physics
// substep (tests, plots).
#include <vector>

#include <Eigen/Core>

#include "bench/harness/episode_observer.hpp"

namespace rappids {

/// A true state sample at the physics rate.
struct PathSample {
  double t_s = 0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
};

class PathRecorder : public EpisodeObserver {
 public:
  void on_physics_step(const PhysicsStepEvent& e) override { path_.push_back({e.t_s, e.truth.p_W}); }
  const std::vector<PathSample>& path() const { return path_; }

 private:
  std::vector<PathSample> path_;
};

}  // namespace rappids
