# paper: the full comparison (about 45 min on two cores). The original
# RAPPIDS, the paper's planner, all twelve one-change ablations
# (rappids+<change> adds one of the paper's changes, paper-<change> removes
# one) and one new heuristic (paper+depth-room: the depth-aware sampler of
# planners/depth_room_sampler.hpp), in forests of 0.02 to 0.2 trees/m^2, on
# the paper's experiment (30 m to the goal, 3 m/s) with a sagging battery,
# so that thrust adaptation matters.
# Seeds: 96 per (variant, density) cell, so that every success rate's Wilson
# 95 % interval is at most +-9.8 points wide (the worst case, p = 0.5).
# Camera: the D435i's field of view at half resolution (320x240, fx = fy =
# 193 px) with stereo-like noise: 3.4x cheaper than 640x480 (0.87 against
# 2.9 s of CPU per episode), which is what makes 96 seeds fit in an hour;
# a 0.6 m planning radius still spans >= 29 px at the 4 m sampling depth.
# 15 variants x 4 densities x 96 seeds = 5760 episodes.
# scripts/reproduce-paper runs it and writes results/paper/.
# Format: bench/harness/suite.hpp.
suite: paper
description: "rappids, paper, the 12 one-change ablations and paper+depth-room; densities 0.02/0.05/0.1/0.2 x 96 seeds; 30 m goal; 320x240 stereo noise; 1 Ah battery from 60 % charge"
seed: 2024

scene_sets:
  - name: rho0.02
    density: 0.02
    seeds: 96
  - name: rho0.05
    density: 0.05
    seeds: 96
  - name: rho0.1
    density: 0.1
    seeds: 96
  - name: rho0.2
    density: 0.2
    seeds: 96

variants:
  - rappids
  - paper
  - rappids+fov-margin
  - rappids+goal-progress
  - rappids+thrust-command
  - rappids+goal-yaw
  - rappids+velocity-check
  - rappids+thrust-adaptation
  - paper-fov-margin
  - paper-goal-progress
  - paper-thrust-command
  - paper-goal-yaw
  - paper-velocity-check
  - paper-thrust-adaptation
  - name: paper+depth-room      # the new heuristic: paper with the depth-aware sampler
    base: paper
    sampler: depth-room
    sampler_params: {block: 8}  # 8 px at 320x240 = the default 16 px at 640x480

episode:
  time_limit_s: 30
  goal_distance: 30
  camera_rate_hz: 30
  camera: {noise: stereo, width: 320, height: 240, fx: 193, fy: 193, cx: 160, cy: 120}
  battery: {capacity_Ah: 1.0, initial_soc: 0.6}   # 15.55 V open-circuit at start, ~0.5 V load sag, ~0.1 V/10 s drain
  record_frames: false       # 1 KB per episode; scripts/reproduce-paper replays one with frames
  planner_latency: none      # plans switch at once: the committed results/paper were made so (suites default to model since issue 14)

planner:
  candidates: 1000
