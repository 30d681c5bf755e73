#pragma once
// Depth images in flight between the camera and the planner: rendered at
// time t, handed over at t + latency; the planner takes the newest one that
// is ready and drops the older ones (as a driver with a one-deep queue).
#include <cstdint>
#include <deque>
#include <optional>
#include <utility>

#include "scenes/camera_model.hpp"

namespace rappids {

struct QueuedImage {
  double taken_t_s = 0;   ///< when it was rendered [s]
  double ready_t_s = 0;   ///< when the planner may have it [s]
  std::uint64_t frame_index = 0;
  DepthImage image;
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
