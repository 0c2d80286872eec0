# CI size of experiments/descriptors/zhang2024_table2.yaml (Zhang et al. 2024 Table 2 / Fig. 16): the same
# scenario, entries and fixed options, 3 of the 12 values of Ts and 3 runs instead of 10. It checks that the
# table and figure pipeline of paper/ works (paper/regenerate.cmake -DSIZE=ci); its numbers are not the paper's.
name: zhang2024-table2-ci
description: CI size of Zhang Table 2 / Fig. 16 (Ts in 100, 1000, 3000; 3 runs), T < Tf vs stagnation stop K = 9
problem:
  generate: {fruits: 20, radius_m: 0.8, height_m: 0.6, seed: 2024}
  objective: distance-2d
  end: closed
seed: 1
sweep:
  grid:
    Ts: [100, 1000, 3000]
entries:
  - label: SA (T < Tf)
    solver: sa
    runs: 3
    set: {M: 100, alpha: 0.9, Tf: 0.02, stagnation: 0}
  - label: SA (stagnation K = 9)
    solver: sa
    runs: 3
    set: {M: 100, alpha: 0.9, Tf: 0.02, stagnation: 9}
