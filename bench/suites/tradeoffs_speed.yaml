# tradeoffs_speed (issue 14, part 5; not yet run): success and
# collision-free rate against the maximum speed (2, 3, 4, 6, 8 m/s) x
# density (0.05, 0.1, 0.2) for paper, rappids+goal-progress and
# paper-fov-margin, with the paper suite's flight settings. 96 seeds per
# cell keep each 95 % interval within about +-10 points: 4320 episodes.
# The grids are sweeps (bench/harness/suite_sweep.hpp): every cell of a row
# flies the same seeds, so the curves are paired.
suite: tradeoffs-speed
description: "success vs v_max 2/3/4/6/8 m/s x density 0.05/0.1/0.2; paper, rappids+goal-progress, paper-fov-margin; 96 seeds"
seed: 2025

scene_sets:
  - name: forest
    seeds: 96
    sweep: {density: [0.05, 0.1, 0.2]}

variants:
  - {name: paper, base: paper, sweep: {v_max: [2, 3, 4, 6, 8]}}
  # rappids has no speed limit of its own: the per-axis check is switched on so that v_max acts
  - {name: rappids+goal-progress, base: rappids+goal-progress, velocity_check: per-axis, sweep: {v_max: [2, 3, 4, 6, 8]}}
  - {name: paper-fov-margin, base: paper-fov-margin, sweep: {v_max: [2, 3, 4, 6, 8]}}

episode:
  time_limit_s: 30
  goal_distance: 30
  camera_rate_hz: 30
  camera: {noise: stereo, width: 320, height: 240, fx: 193, fy: 193, cx: 160, cy: 120}
  battery: {capacity_Ah: 1.0, initial_soc: 0.6}
  record_frames: false
  planner_latency: model      # (the default) on the xavier profile, as in tradeoffs_budget

planner:
  candidates: 1000
  platform: xavier
