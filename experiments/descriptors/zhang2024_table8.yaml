# Zhang et al. 2024 (Agronomy 14, 80), section 5.3, Table 8: task allocation for three arms, 10-60 fruits, seven
# regions P1..P7. Three discs of 0.8 m on a row 1 m apart cannot give seven regions: arms 1 and 3 stand 2 m apart and
# share nothing, so a row has five (R1, R2, R3, R1+R2, R2+R3). Seven regions need every pair and all three to overlap,
# as three arms on a triangle do; Fig. 13b is not reproduced in the text, so we take an equilateral triangle of 1 m
# sides (our assumption) and show the row beside it. Regions by arm set: region.R1..R3 (single-arm, Zhang P1-P3),
# region.R1+R2, R1+R3, R2+R3 (pairs) and region.R1+R2+R3 (all three); the paper does not say which P is which pair.
#   pickopt run embedded:zhang2024_table8 --out DIR
#   pickopt report DIR --group-by entry,problem.bases_m,problem.generate.fruits --metrics region.R1+R2+R3,volume.R1,volume.R2,volume.R3,volume_spread,makespan,reduction_vs_greedy_pct
#
# What we get (master seed 1, 5 fruit sets per size, 1.1 s in all): on the triangle all seven regions are populated
# (60 fruits: 15.8 shared by two or three arms, 3.4 by all three); on the row R1+R3 and R1+R2+R3 stay empty. The
# greedy keeps the volumes within 1.4-4.0 fruits (Zhang's Table 8: 1-6). makespan proves every instance: at 60
# fruits 5.9 % (triangle) and 8.5 % (row) shorter than the greedy under the collision rule, 10.6 % and 15.5 % sharing
# fruits.
name: zhang2024-table8
description: Zhang 2024 Table 8, task allocation for three arms (triangle of 1 m sides, and a row), 0.8 m disc reach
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
    problem.generate.fruits: [10, 20, 30, 40, 50, 60]
    problem.generate.seed: [1, 2, 3, 4, 5]
entries:
  - {label: Zhang greedy, method: zhang-greedy}
  - {label: balanced fruit, method: balanced-fruit}
  - {label: makespan (regions), method: makespan}
  - {label: makespan (fruits), method: makespan, set: {sharing: fruit}}
