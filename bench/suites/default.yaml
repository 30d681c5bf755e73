# default: the README's main job, 11.5 minutes on two idle cores. The original
# RAPPIDS, the paper's planner and four one-change ablations of the paper's
# planner, in sparse, medium and dense forests, the paper's experiment
# (30 m to the goal, the D435i's field of view with stereo-like noise).
# Seeds: 96 per (variant, density) cell, so that every success rate's Wilson
# 95 % interval is at most +-9.8 points wide (the worst case, p = 0.5): the
# tables decide comparisons of 20 points and more.
# Camera: the D435i's field of view at half resolution (320x240, fx = fy =
# 193 px), as in the paper suite: a quarter of the rays of 640x480 and about
# 3x cheaper per episode, which is what lets 96 seeds fit; the planner's
# 0.6 m radius still spans >= 29 px at its 4 m sampling depth, and
# 640x480 stays one `camera:` line away for a rerun of a chosen comparison.
# Time limit: 20 s. A reached flight takes 10.8 s (median; 99th percentile
# 19.3 s) in results/paper; 1 % of its successes came later, at most 4 of 96
# in any of these cells, while a timeout costs its full limit in CPU (a third
# of all episodes time out), so 30 s would make those half as dear again.
# 6 variants x 3 densities x 96 seeds = 1728 episodes; measured 626 s on two
# cores with the planner latency modelled (2026-12-24; 538 s on 2026-12-23's
# machine for the same CPU time, 687 s before the latency was modelled).
# Format: bench/harness/suite.hpp.
suite: default
description: "rappids vs paper and four paper-minus-one ablations; densities 0.05/0.1/0.2; 96 seeds; 30 m goal; 320x240 stereo noise; 20 s limit"
seed: 1

scene_sets:
  - name: sparse
    family: sparse          # 0.05 trees/m^2
    seeds: 96
  - name: medium
    family: medium          # 0.1
    seeds: 96
  - name: dense
    family: dense           # 0.2
    seeds: 96

variants:
  - rappids
  - paper
  - paper-fov-margin        # samples the whole field of view
  - paper-goal-progress     # exploration utility instead of goal progress
  - paper-thrust-command    # IMU acceleration as the planner's a0
  - paper-velocity-check    # no per-axis speed limit

episode:
  time_limit_s: 20
  goal_distance: 30
  camera_rate_hz: 30
  camera: {noise: stereo, width: 320, height: 240, fx: 193, fy: 193, cx: 160, cy: 120}
  record_frames: true
  # planner_latency is not given: suites model it (a plan takes effect after
  # the planner's modelled time on the xavier profile, the paper's companion
  # computer; no new image is planned meanwhile)

planner:
  candidates: 1000
