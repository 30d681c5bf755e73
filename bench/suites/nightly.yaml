# nightly: a fixed, small, deterministic subset for regression tracking
# (40 episodes, about 160 s of CPU: under two minutes on two cores). Never change it casually: its
# records are compared night to night. Besides the paper's planner and the
# original, it covers the two changes that need the simulated vehicle
# (thrust command a0 and thrust adaptation, with a sagging battery) and
# rough ground with bushes. Format: bench/harness/suite.hpp.
suite: nightly
description: "regression subset: rappids, paper, paper-thrust-command, paper-thrust-adaptation; sparse and dense (4 seeds), medium with rough ground and bushes (2 seeds); 640x480 stereo noise; sagging battery"
seed: 20240601

scene_sets:
  - name: sparse
    family: sparse
    seeds: 4
    first_seed: 101
  - name: dense
    family: dense
    seeds: 4
    first_seed: 101
  - name: medium-rough       # rough ground episodes cost ~4x more CPU: only two
    family: medium
    spec: {rough_ground: true, ground_roughness: 0.15, bush_density: 0.02}
    seeds: 2
    first_seed: 101

variants:
  - rappids
  - paper
  - paper-thrust-command
  - paper-thrust-adaptation

episode:
  time_limit_s: 30
  goal_distance: 30
  camera_rate_hz: 30
  camera: {noise: stereo}
  battery: {capacity_Ah: 1.0, initial_soc: 0.6}
  record_frames: true
  planner_latency: none      # as the baseline commit's records were made (suites default to model since issue 14)

planner:
  candidates: 1000
