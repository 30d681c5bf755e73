# calibrate: the frames `rappids-bench calibrate` fits a platform profile on
# (bench/platforms/reference.json was fitted on it). Varied on purpose, so
# that each operation kind's cost can be told apart: two image sizes, two
# densities, three candidate budgets, samplers with and without the margin,
# with and without the velocity check. 48 short episodes (~2 min of CPU).
suite: calibrate
description: "frames for fitting platform profiles: 320x240 and 640x480, densities 0.05/0.2, 250/1000/4000 candidates"
seed: 7

scene_sets:
  - name: small
    family: medium
    spec: {length: 20}
    seeds: 1
    episode: {camera: {width: 320, height: 240, fx: 193, fy: 193, cx: 160, cy: 120}}
    sweep: {density: [0.05, 0.2], planner.candidates: [250, 1000, 4000]}
  - name: large
    family: medium
    spec: {length: 20}
    seeds: 1
    sweep: {density: [0.05, 0.2], planner.candidates: [250, 1000, 4000]}

variants:
  - rappids
  - paper
  - paper-fov-margin
  - paper-velocity-check

episode:
  time_limit_s: 8
  goal_distance: 15
  camera_rate_hz: 30
  camera: {noise: stereo}
  record_frames: false
  planner_latency: none      # every frame planned: the frames a profile is fitted on do not depend on a profile
