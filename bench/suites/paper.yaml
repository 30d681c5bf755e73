# paper: the full comparison (about an hour on two cores). The original
# RAPPIDS, the paper's planner and all twelve one-change ablations
# (rappids+<change> adds one of the paper's changes, paper-<change> removes
# one), in forests of 0.02 to 0.2 trees/m^2, on the paper's experiment
# (30 m to the goal, D435i at 640x480 with stereo-like noise) with a
# sagging battery, so that thrust adaptation matters.
# 14 variants x 4 densities x 45 seeds = 2520 episodes; measured ~2.45 s of
# CPU each, ~6200 s in all (about 52 min on two free cores).
# Format: bench/harness/suite.hpp.
suite: paper
description: "rappids, paper and the 12 one-change ablations; densities 0.02/0.05/0.1/0.2; 30 m goal; 640x480 stereo noise; 1 Ah battery from 60 % charge"
seed: 2024

scene_sets:
  - name: rho0.02
    density: 0.02
    seeds: 45
  - name: rho0.05
    density: 0.05
    seeds: 45
  - name: rho0.1
    density: 0.1
    seeds: 45
  - name: rho0.2
    density: 0.2
    seeds: 45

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

episode:
  time_limit_s: 30
  goal_distance: 30
  camera_rate_hz: 30
  camera: {noise: stereo}
  battery: {capacity_Ah: 1.0, initial_soc: 0.6}   # 15.55 V open-circuit at start, ~0.5 V load sag, ~0.1 V/10 s drain
  record_frames: true

planner:
  candidates: 1000
