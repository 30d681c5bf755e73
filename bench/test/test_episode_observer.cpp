// The episode observer seam: observers see every frame, control step and
// physics step in order, the end once with the complete record, the
// planner's result on planned frames and the contact on a collision - and
// an observed episode's record equals an unobserved one's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "bench/harness/episode.hpp"
#include "bench/harness/path_recorder.hpp"
#include "bench/harness/suite_run.hpp"
#include "bench/harness/variant.hpp"
#include "bench/test/episode_test_scenes.hpp"
#include "scenes/forest_generator.hpp"
#include "scenes/forest_spec.hpp"

namespace rappids {
namespace {

/// Counts events and checks their order and consistency as they arrive.
class CheckingObserver : public EpisodeObserver {
 public:
  void on_frame(const FrameEvent& e) override {
    EXPECT_FALSE(ended_);
    EXPECT_GE(e.t_s, last_t_);
    EXPECT_LE(e.image_t_s, e.t_s);
    EXPECT_EQ(e.record.t_s, e.t_s);
    EXPECT_EQ(e.record.planned, e.plan != nullptr);
    EXPECT_EQ(e.plan != nullptr, e.input != nullptr);
    if (e.plan) {
      ++planned_;
      EXPECT_EQ(e.plan->status, e.record.status);
      EXPECT_EQ(static_cast<std::uint64_t>(e.plan->candidates), e.record.candidates_sampled);
      EXPECT_EQ(e.plan->found(), e.record.switched);
      EXPECT_EQ(e.input->depth, &e.image);
      if (e.plan->found()) {
        // The tracked trajectory is this frame's plan, started at the image's time.
        ASSERT_NE(e.tracked, nullptr);
        EXPECT_EQ(e.tracked->t0_s, e.image_t_s);
        ASSERT_TRUE(e.tracked->frame_index.has_value());
        EXPECT_EQ(*e.tracked->frame_index, e.frame_index);
        EXPECT_TRUE(e.tracking_active);
        ++found_;
      } else {
        EXPECT_EQ(e.plan->status.collision_free, 0u);
        EXPECT_NE(e.plan->exit, PlanExit::kFound);
      }
    }
    ++frames_;
    frame_stage_ = true;
  }
  void on_control(const ControlEvent& e) override {
    EXPECT_FALSE(ended_);
    EXPECT_GE(e.t_s, last_t_);
    last_t_ = e.t_s;
    ++controls_;
  }
  void on_physics_step(const PhysicsStepEvent& e) override {
    EXPECT_FALSE(ended_);
    EXPECT_GT(e.t_s, e.t_prev_s);
    EXPECT_GE(e.t_prev_s, last_step_t_);
    last_step_t_ = e.t_s;
    ++steps_;
  }
  void on_end(const EndEvent& e) override {
    EXPECT_FALSE(ended_);
    ended_ = true;
    end_ = e.record.end;
    contact_ = e.contact.has_value();
    if (e.contact) contact_t_ = e.contact->t_s;
    record_frames_ = e.record.frames.size();
    record_planned_ = e.record.frames_planned;
  }

  int frames_ = 0, planned_ = 0, found_ = 0, controls_ = 0, steps_ = 0;
  bool ended_ = false, contact_ = false, frame_stage_ = false;
  EpisodeEnd end_ = EpisodeEnd::kError;
  double contact_t_ = NAN, last_t_ = -1, last_step_t_ = -1;
  std::size_t record_frames_ = 0;
  std::uint64_t record_planned_ = 0;
};

EpisodeConfig short_config() { return paper_test_config(160, 120, 5.0); }

TEST(EpisodeObserver, SeesEveryEventInOrderAndDoesNotChangeTheRecord) {
  ForestSpec spec = ForestSpec::preset("medium");
  const EmbreeDevice device;
  const World world(generate_forest(spec, 3), device);
  const EpisodeConfig cfg = short_config();
  EpisodeIdentity id;
  id.episode_seed = 5;
  const auto registry = make_builtin_strategy_registry();
  const EpisodeOutput plain = run_episode(world, cfg, id, registry);

  CheckingObserver obs;
  PathRecorder path;
  EpisodeOptions opt;
  opt.observers = {&obs, &path};
  const EpisodeOutput watched = run_episode(world, cfg, id, registry, opt);
  EXPECT_EQ(deterministic_view(to_json(plain.record)), deterministic_view(to_json(watched.record)));

  const EpisodeRecord& r = watched.record;
  EXPECT_TRUE(obs.ended_);
  EXPECT_EQ(obs.end_, r.end);
  EXPECT_EQ(static_cast<std::size_t>(obs.frames_), r.frames.size());
  EXPECT_EQ(obs.record_frames_, r.frames.size());
  EXPECT_EQ(static_cast<std::uint64_t>(obs.planned_), r.frames_planned);
  EXPECT_GT(obs.found_, 0);
  // 100 Hz control, 1 kHz physics: ten substeps per control step (the last
  // step may end early on a collision or divergence).
  const int controls = obs.controls_;
  EXPECT_NEAR(controls, std::llround(r.end_time_s * cfg.settings.control_rate_hz), 1);
  EXPECT_LE(obs.steps_, 10 * controls);
  EXPECT_GE(obs.steps_, 10 * (controls - 1));
  EXPECT_EQ(path.path().size(), static_cast<std::size_t>(obs.steps_));
  // The path recorder's samples sum to the record's path length.
  double length = 0;
  Eigen::Vector3d prev = world.mission.start;
  for (const PathSample& s : path.path()) {
    length += (s.p_W - prev).norm();
    prev = s.p_W;
  }
  EXPECT_DOUBLE_EQ(length, r.path_length_m);
}

TEST(EpisodeObserver, ACollisionComesWithItsContact) {
  const EmbreeDevice device;
  const World world(single_trunk_forest(8.0, 0.2), device);
  EpisodeConfig cfg = short_config();
  cfg.settings.time_limit_s = 10.0;
  CheckingObserver obs;
  EpisodeOptions opt;
  opt.scripted_W = Trajectory({0, 0, 1}, {0, 0, 0}, {0, 0, 0}, {14, 0, 1}, 7.0);
  opt.observers = {&obs};
  const EpisodeOutput out = run_episode(world, cfg, EpisodeIdentity{}, make_builtin_strategy_registry(), opt);
  ASSERT_EQ(out.record.end, EpisodeEnd::kCollision);
  EXPECT_TRUE(obs.contact_);
  EXPECT_EQ(obs.contact_t_, out.record.end_time_s);
  EXPECT_EQ(obs.planned_, 0);  // scripted: the planner never runs
}

/// Keeps the estimate the controller acted on at each control step, and
/// checks that every plan starts from the estimate at its image's instant.
class StartStateObserver : public EpisodeObserver {
 public:
  void on_control(const ControlEvent& e) override { estimates_.emplace_back(e.t_s, e.estimate); }
  void on_frame(const FrameEvent& e) override {
    if (!e.input) return;
    ++planned_;
    // The controller's estimate at the image's instant (on_control for that
    // instant came before, or comes right after with zero latency).
    pending_.push_back({e.image_t_s, e.estimate, e.input->v0_C, e.X_WC});
  }
  void check() const {
    ASSERT_GT(planned_, 10);
    for (const Pending& p : pending_) {
      const auto it = std::find_if(estimates_.begin(), estimates_.end(),
                                   [&](const auto& te) { return std::abs(te.first - p.image_t) < 1e-9; });
      ASSERT_NE(it, estimates_.end()) << "no control step at " << p.image_t;
      const RigidBodyState& at_render = it->second;
      EXPECT_EQ(p.start.p_W, at_render.p_W) << "t = " << p.image_t;
      EXPECT_EQ(p.start.v_W, at_render.v_W) << "t = " << p.image_t;
      EXPECT_EQ(p.start.q_WB.coeffs(), at_render.q_WB.coeffs()) << "t = " << p.image_t;
      // The planner's v0 is that estimate's velocity in the planning camera frame.
      EXPECT_TRUE(p.v0_C.isApprox(p.X_WC.linear().transpose() * at_render.v_W, 1e-12));
      EXPECT_LT((p.X_WC.translation() - at_render.p_W).norm(), 0.2);  // the camera sits on that body pose
    }
  }

 private:
  struct Pending {
    double image_t;
    RigidBodyState start;
    Eigen::Vector3d v0_C;
    Eigen::Isometry3d X_WC;
  };
  std::vector<std::pair<double, RigidBodyState>> estimates_;
  std::vector<Pending> pending_;
  int planned_ = 0;
};

// Issue 10, item 3: the planner plans from the state estimate at the
// instant the image was taken, with and without camera latency (with zero
// latency that is the estimate the controller uses at the same instant).
TEST(EpisodeObserver, PlansStartFromTheEstimateAtTheRenderInstant) {
  ForestSpec spec = ForestSpec::preset("medium");
  const EmbreeDevice device;
  const World world(generate_forest(spec, 3), device);
  for (const double latency : {0.0, 0.03}) {
    EpisodeConfig cfg = short_config();
    cfg.settings.camera_latency_s = latency;
    ASSERT_GT(cfg.vehicle.estimator.velocity_sigma_m_s, 0.0);  // noisy estimates: the instants must match exactly
    StartStateObserver obs;
    EpisodeOptions opt;
    opt.observers = {&obs};
    EpisodeIdentity id;
    id.episode_seed = 11;
    run_episode(world, cfg, id, make_builtin_strategy_registry(), opt);
    SCOPED_TRACE(latency);
    obs.check();
  }
}

}  // namespace
}  // namespace rappids
