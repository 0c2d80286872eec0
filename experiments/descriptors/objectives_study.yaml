# Issue 11, the objectives against each other: each plan is the proven optimum (method exact: order and IK branches
# by dynamic programming) for one objective, and every row reports what that plan costs in all the others: tool
# travel (distance_m), Ma's weighted joint cost (weight x degrees), motion time (s), electrical energy (Wh, the
# dynamics model) and gear damage (ppm of the rated life, summed over the joints). AUBO-i5 (inertials from AUBO's
# URDF; motors, idle power and rated torques partly ASSUMED, see core/robots/aubo_i5.yaml), 8 fruits on a trellis
# in front of the arm, 4 scenes; with Ma's fixed drop-off and with continuous picking (Zhang's end-picker: the
# arm goes from fruit to fruit, so the order matters far more).
#   pickopt run embedded:objectives_study --out DIR
#   pickopt report DIR --group-by problem.drop_off_m,problem.objective --metrics distance_m,weighted_joint_cost,motion_time_s,energy_wh,gear_damage_ppm
# What it shows is in paper/main.tex (section "Objectives against each other") and the README; the numbers there
# are regenerated from this descriptor.
name: objectives-study
description: proven-optimal plans for each objective, priced in every other objective (AUBO-i5, 8 fruits)
task: plan
problem:
  generate: {fruits: 8, shape: trellis, distance_m: 0.45, width_m: 0.5, rows: 2, row_spacing_m: 0.15, height_m: 0.3, jitter_m: 0.03, seed: 1}
  robot: aubo_i5
  approach: horizontal
  pre_pick_offset_m: 0.02
  drop_off_m: "0,-0.385,0.3"
seed: 1
sweep:
  grid:
    problem.drop_off_m: ["0,-0.385,0.3", none]
    problem.objective: [distance-3d, joint-weighted, time, energy, wear]
    problem.generate.seed: [1, 2, 3, 4]
entries:
  - {label: exact, method: exact}
