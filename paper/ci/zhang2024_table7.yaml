# CI size of experiments/descriptors/zhang2024_table7.yaml (Zhang et al. 2024 Table 7): the same arms, reach and
# methods, 3 of the 6 sizes and 2 fruit sets instead of 10. It checks the table pipeline of paper/ (paper/regenerate.cmake
# -DSIZE=ci); its numbers are not the paper's.
name: zhang2024-table7-ci
description: CI size of Zhang Table 7 (10, 20, 40 fruits; 2 fruit sets), two arms 1 m apart, 0.8 m disc reach
task: allocate
problem:
  generate: {fruits: 10, radius_m: 0.8, seed: 1}
  arms: 2
  spacing_m: 1
  reach: disc
  reach_radius_m: 0.8
seed: 1
sweep: {grid: {problem.generate.fruits: [10, 20, 40], problem.generate.seed: [1, 2]}}
entries:
  - {label: Zhang greedy, method: zhang-greedy}
  - {label: balanced fruit, method: balanced-fruit}
  - {label: makespan (regions), method: makespan}
  - {label: makespan (fruits), method: makespan, set: {sharing: fruit}}
