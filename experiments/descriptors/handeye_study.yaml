# Hand-eye (pose-pair) methods on synthetic eye-to-hand data with a known camera pose (task handeye): marker pose
# noise in rotation and translation, 10 data sets of 15 pairs per level, the same data for every method.
#   pickopt run embedded:handeye_study --out DIR && pickopt report DIR
name: handeye-study
description: hand-eye methods under marker-pose noise (synthetic eye-to-hand pairs, known truth)
task: handeye
problem:
  setup: eye-to-hand
  synthetic: {pairs: 15, max_tilt_deg: 45, seed: 2024}
seed: 1
sweep:
  zip:
    problem.synthetic.rotation_noise_deg: [0.05, 0.2, 0.5]
    problem.synthetic.translation_noise_m: [0.0005, 0.002, 0.005]
entries:
  - {method: tsai, runs: 10}
  - {method: park, runs: 10}
  - {method: daniilidis, runs: 10}
  - {method: shah, runs: 10}
  - {method: ceres, runs: 10}
