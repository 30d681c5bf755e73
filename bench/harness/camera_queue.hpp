#pragma once
// Depth images in flight between the camera and the planner: rendered at
// time t, handed over at t + latency; the planner takes the newest one that
// is ready and drops the older ones (as a driver with a one-deep queue).
#include <cstdint>
#include <deque>
#include <optional>
#include <utility>

#include <Eigen/Geometry>

#include "bench/sim/rigid_body.hpp"
#include "scenes/camera_model.hpp"

namespace rappids {

struct QueuedImage {
  double taken_t_s = 0;   ///< when it was rendered [s]
  double ready_t_s = 0;   ///< when the planner may have it [s]
  std::uint64_t frame_index = 0;
  DepthImage image;
  /// The state the planner plans from: the estimate at the render instant,
  /// and the planner's initial acceleration then [m/s^2].
  RigidBodyState estimate;
  Eigen::Vector3d a0_W = Eigen::Vector3d::Zero();
  /// The true camera pose the image was rendered at.
  Eigen::Isometry3d X_WC_render = Eigen::Isometry3d::Identity();
};

class CameraQueue {
 public:
  void push(QueuedImage image) { pending_.push_back(std::move(image)); }
  /// The newest image ready at time t [s] (older ready ones are dropped).
  std::optional<QueuedImage> take_ready(double t) {
    std::optional<QueuedImage> ready;
    while (!pending_.empty() && pending_.front().ready_t_s <= t + 1e-9) {
      ready = std::move(pending_.front());
      pending_.pop_front();
    }
    return ready;
  }

 private:
  std::deque<QueuedImage> pending_;
};

}  // namespace rappids
