# smoke: the CI suite. The original RAPPIDS and the paper's planner on two
# short forests (15 m to the goal) at 320x240; runs in well under a minute
# on two cores (measured: 12 episodes, ~3 s of CPU). Format: bench/harness/suite.hpp.
suite: smoke
description: "CI smoke test: rappids vs paper, sparse and medium forests, 15 m goal, 320x240 camera"
seed: 1

scene_sets:
  - name: sparse
    family: sparse
    spec: {length: 20}
    seeds: 3
  - name: medium
    family: medium
    spec: {length: 20}
    seeds: 3

variants:
  - rappids
  - paper

episode:
  time_limit_s: 20
  goal_distance: 15
  camera_rate_hz: 30
  camera: {width: 320, height: 240, fx: 193, fy: 193, cx: 160, cy: 120}
  record_frames: true

planner:
  candidates: 1000
