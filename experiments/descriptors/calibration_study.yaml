# The calibration study (issue 9): every point-pair eye-to-hand method (Zhang et al. 2024 section 3.3 and beyond)
# on synthetic pairs with a known camera pose, under three noise levels and three outlier fractions, 10 data sets
# each. Repetition r of a grid point draws the same 20 pairs for every method (paired comparison; task.hpp).
# Rows: rotation_error_deg, translation_error_mm (against the truth), rms_mm (fit residual over the inliers),
# outliers_missed, inliers_rejected, runtime_s.
#   pickopt run embedded:calibration_study --out DIR && pickopt report DIR
name: calibration-study
description: point-pair calibration methods under noise and outliers (synthetic pairs, known truth)
task: calibrate
problem:
  synthetic: {pairs: 20, noise_m: 0.002, outlier_m: 0.05, seed: 2024}
seed: 1
sweep:
  grid:
    problem.synthetic.noise_m: [0.001, 0.003, 0.01]
    problem.synthetic.outlier_fraction: [0, 0.1, 0.2]
entries:
  - {label: affine-ls (Zhang eq. 24), method: affine-ls, runs: 10}
  - {label: rigid-svd, method: rigid-svd, runs: 10}
  - {label: rigid-svd + RANSAC, method: rigid-svd, runs: 10, set: {ransac_threshold_m: 0.03}}
  - {label: ceres huber, method: ceres, runs: 10, set: {loss: huber, loss_scale_m: 0.01}}
  - {label: ipopt, method: ipopt, runs: 10}
  - {label: nlopt slsqp, method: nlopt, runs: 10}
