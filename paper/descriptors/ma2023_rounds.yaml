# The paper's Ma et al. 2023 Tables 4-6 counterpart: the multiple-weighting method's per-round table on one scene of
# 5, 10 and 20 pears (the scenes of experiments/descriptors/ma2023_tables4_6.yaml, seed 1), for
# `pickopt report DIR --layout rounds`.
name: ma2023-rounds
description: Ma 2023 Tables 4-6 layout, multiple weighting on 5/10/20 pears (ROCR6, fixed drop-off), one scene each
task: plan
problem:
  generate: {fruits: 5, shape: trellis, distance_m: 0.42, width_m: 0.5, rows: 3, row_spacing_m: 0.1, height_m: 0.2, jitter_m: 0.03, seed: 1}
  robot: rocr6
  approach: horizontal
  pre_pick_offset_m: 0.02
  drop_off_m: "0,-0.385,0.25"
  objective: joint-weighted
seed: 1
sweep: {grid: {problem.generate.fruits: [5, 10, 20]}}
entries:
  - {label: multiple weighting, method: multi-weight}
