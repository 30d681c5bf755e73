#include "bench/harness/end_conditions.hpp"

#include <cmath>
#include <sstream>

#include <Eigen/Geometry>

namespace rappids {
namespace {

bool finite(const RigidBodyState& s) {
  return s.p_W.allFinite() && s.v_W.allFinite() && s.q_WB.coeffs().allFinite() && s.w_B.allFinite();
}

const char* surface_name(SurfaceKind kind) {
  switch (kind) {
    case SurfaceKind::kGround: return "the ground";
    case SurfaceKind::kSphere: return "a bush";
    default: return "a tree";
  }
}

}  // namespace

std::optional<EndDecision> EndConditions::diverged(const RigidBodyState& x, double t) const {
  const auto end = [t](const char* message) { return EndDecision{EpisodeEnd::kDiverged, t, message, std::nullopt}; };
  if (!finite(x)) return end("non-finite state");
  const Eigen::Vector3d z_B = x.q_WB.normalized() * Eigen::Vector3d::UnitZ();
  const Mission& m = world_.mission;
  const double margin = set_.bounds_margin_m;
  const double ground = m.ground.height(x.p_W.x(), x.p_W.y());
  if (z_B.z() < 0.0 || x.p_W.x() < m.area_min.x() - margin || x.p_W.x() > m.area_max.x() + margin ||
      x.p_W.y() < m.area_min.y() - margin || x.p_W.y() > m.area_max.y() + margin || x.p_W.z() < ground - 1.0 ||
      x.p_W.z() > ground + margin)
    return end("left the flight envelope");
  return std::nullopt;
}

std::optional<EndDecision> EndConditions::collision(const Eigen::Vector3d& p_prev, double t_prev,
                                                    const RigidBodyState& x, double t) const {
  const std::optional<double> s_hit = world_.truth.first_contact_segment(p_prev, x.p_W, set_.physical_radius_m);
  if (!s_hit) return std::nullopt;
  Contact c;
  c.t_s = t_prev + *s_hit * (t - t_prev);
  c.p_W = p_prev + *s_hit * (x.p_W - p_prev);
  c.surface = world_.truth.nearest(c.p_W);
  std::ostringstream msg;
  msg << "contact at (" << c.p_W.x() << ", " << c.p_W.y() << ", " << c.p_W.z() << ") with "
      << surface_name(c.surface.kind);
  return EndDecision{EpisodeEnd::kCollision, c.t_s, msg.str(), c};
}

std::optional<EndDecision> EndConditions::reached(const RigidBodyState& x, double t) {
  const double d_goal = (x.p_W - world_.mission.goal).norm();
  if (d_goal > set_.goal_tolerance_m) return std::nullopt;
  if (std::isnan(first_in_goal_s_)) first_in_goal_s_ = t;
  if (x.v_W.norm() < set_.goal_speed_mps) return EndDecision{EpisodeEnd::kReached, t, "", std::nullopt};
  return std::nullopt;
}

}  // namespace rappids
