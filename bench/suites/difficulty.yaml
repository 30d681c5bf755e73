# difficulty: several episodes per scene for the `paper` planner, so that a
# scene's success is a rate and not 0/1 (issue 15 part 4: the per-scene
# Spearman correlation of the scene difficulty metrics with success). The
# paper suite's settings and scene sets (same names, seed and densities, so
# the scenes are the paper suite's scenes s1..s12 of every density and
# episode e0 of each is the paper suite's `paper` episode); 8 episodes per
# scene differ in the noise streams and the planner's sampling only.
# 4 densities x 12 scenes x 8 episodes = 384 episodes (~10 min on two cores).
# scripts/difficulty_report.py joins its records with `rappids-bench
# difficulty`'s scenes.jsonl; results/difficulty/ holds the outcome.
suite: difficulty
description: "paper planner only, the paper suite's first 12 scenes per density x 8 episodes each (per-scene success rates for the difficulty metrics)"
seed: 2024

scene_sets:
  - name: rho0.02
    density: 0.02
    seeds: 12
    episodes_per_scene: 8
  - name: rho0.05
    density: 0.05
    seeds: 12
    episodes_per_scene: 8
  - name: rho0.1
    density: 0.1
    seeds: 12
    episodes_per_scene: 8
  - name: rho0.2
    density: 0.2
    seeds: 12
    episodes_per_scene: 8

variants:
  - paper

episode:
  time_limit_s: 30
  goal_distance: 30
  camera_rate_hz: 30
  camera: {noise: stereo, width: 320, height: 240, fx: 193, fy: 193, cx: 160, cy: 120}
  battery: {capacity_Ah: 1.0, initial_soc: 0.6}
  record_frames: false
  planner_latency: none      # as the paper suite, whose e0 records these repeat

planner:
  candidates: 1000
