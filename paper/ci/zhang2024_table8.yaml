# CI size of experiments/descriptors/zhang2024_table8.yaml (Zhang et al. 2024 Table 8): the same two arrangements
# and methods, 3 of the 6 sizes and 2 fruit sets instead of 5. It checks the table pipeline of paper/; its numbers are
# not the paper's.
name: zhang2024-table8-ci
description: CI size of Zhang Table 8 (10, 30, 60 fruits; 2 fruit sets), three arms on a triangle and on a row
task: allocate
problem:
  generate: {fruits: 10, radius_m: 0.8, seed: 1}
  bases_m: "0,0;1,0;0.5,0.8660254"
  reach: disc
  reach_radius_m: 0.8
seed: 1
sweep:
  grid:
    problem.bases_m: ["0,0;1,0;0.5,0.8660254", "0,0;1,0;2,0"]
    problem.generate.fruits: [10, 30, 60]
    problem.generate.seed: [1, 2]
entries:
  - {label: Zhang greedy, method: zhang-greedy}
  - {label: balanced fruit, method: balanced-fruit}
  - {label: makespan (regions), method: makespan}
  - {label: makespan (fruits), method: makespan, set: {sharing: fruit}}
