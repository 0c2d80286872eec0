# CI size of experiments/descriptors/zhang2024_table4.yaml (Zhang et al. 2024 Table 4 / Fig. 18): 3 of the 12
# values of alpha, 3 runs instead of 10 (paper/regenerate.cmake -DSIZE=ci); its numbers are not the paper's.
name: zhang2024-table4-ci
description: CI size of Zhang Table 4 / Fig. 18 (alpha in 0.9, 0.95, 0.99; 3 runs), T < Tf vs stagnation stop K = 9
problem:
  generate: {fruits: 20, radius_m: 0.8, height_m: 0.6, seed: 2024}
  objective: distance-2d
  end: closed
seed: 1
sweep:
  grid:
    alpha: [0.9, 0.95, 0.99]
entries:
  - label: SA (T < Tf)
    solver: sa
    runs: 3
    set: {Ts: 3000, M: 150, Tf: 0.02, stagnation: 0}
  - label: SA (stagnation K = 9)
    solver: sa
    runs: 3
    set: {Ts: 3000, M: 150, Tf: 0.02, stagnation: 9}
