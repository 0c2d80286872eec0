# CI size of experiments/descriptors/zhang2024_table3.yaml (Zhang et al. 2024 Table 3 / Fig. 17): 3 of the 12
# values of M, 3 runs instead of 10 (paper/regenerate.cmake -DSIZE=ci); its numbers are not the paper's.
name: zhang2024-table3-ci
description: CI size of Zhang Table 3 / Fig. 17 (M in 25, 150, 300; 3 runs), T < Tf vs stagnation stop K = 9
problem:
  generate: {fruits: 20, radius_m: 0.8, height_m: 0.6, seed: 2024}
  objective: distance-2d
  end: closed
seed: 1
sweep:
  grid:
    M: [25, 150, 300]
entries:
  - label: SA (T < Tf)
    solver: sa
    runs: 3
    set: {Ts: 3000, alpha: 0.9, Tf: 0.02, stagnation: 0}
  - label: SA (stagnation K = 9)
    solver: sa
    runs: 3
    set: {Ts: 3000, alpha: 0.9, Tf: 0.02, stagnation: 9}
