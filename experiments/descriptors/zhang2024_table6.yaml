# Zhang et al. 2024 (Agronomy 14, 80), section 5.2, Table 6: picking time before (random traversal) and after SA for
# 2, 4, 6, 8 and 10 pears, AUBO-i5 with the pick-place integrated end-picker: the tool comes from below (Fig. 23: to
# the lower part of the target, then up to it) and the fruit falls into the collection tube, so there is no drop-off
# (continuous picking).
#   pickopt run embedded:zhang2024_table6 --out DIR && pickopt report DIR --group-by entry,problem.generate.fruits --metrics task_time_s,fruits_planned,unreachable
#
# Here: fruits uniform in a 0.6 m disc 0.5 m above the base (Zhang does not print their positions), the pre-pick point
# 0.1 m below each fruit (assumed), the objective is the synchronised joint motion time (trapezoidal profiles with the
# AUBO-i5's velocity limits and assumed accelerations; the pick segment at V1 / 10, Ma eq. 3), no dwell (the
# end-picker's cutting time adds the same to both orders). SA runs on the plan's pairwise relaxation and is re-scored
# with exact branches; random traversal is the `random` solver (a uniformly random order, exact branches). Five scenes
# per size, 3 runs each; the proven optimum (exact) beside them.
#
# What Zhang report: 11.94 -> 12.14 s (2 fruits, -1.7 %), 28.65 -> 23.51 (17.9 %), 41.59 -> 31.24 (24.9 %),
# 50.98 -> 39.61 (22.3 %), 63.43 -> 46.58 s (26.6 %): about 20 %, growing with the number of fruits, picking time
# including the end-picker's work. What we get (master seed 1): motion time 3.86 -> 3.84 s (2 fruits, 0.3 %), 7.59 -> 7.11
# (6.4 %), 11.59 -> 10.63 (8.3 %), 14.88 -> 13.27 (10.8 %), 18.72 -> 15.99 s (14.6 %), the exact optimum 15.71 s at 10:
# the saving grows with the number of fruits as in the paper, and is smaller because our times exclude the end-picker's
# fixed work and our fruits lie closer together. One or two fruits per scene at 8 and 10 lie outside the reachable
# poses (the unreachable column) and are left out of every method alike.
name: zhang2024-table6
description: Zhang 2024 Table 6, random traversal vs SA picking time for 2-10 fruits (AUBO-i5, end-picker from below, continuous picking)
task: plan
problem:
  generate: {fruits: 2, shape: disc, radius_m: 0.6, height_m: 0.5, seed: 1}
  robot: aubo_i5
  approach: vertical-up
  pre_pick_offset_m: 0.1
  drop_off_m: none
  dwell_s: 0
  objective: time
seed: 1
sweep: {grid: {problem.generate.fruits: [2, 4, 6, 8, 10], problem.generate.seed: [1, 2, 3, 4, 5]}}
entries:
  - {label: random traversal, method: random, runs: 3}
  - {label: SA, method: sa, runs: 3}
  - {label: proven optimum, method: exact}
