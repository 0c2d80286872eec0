# Ma et al. 2023 section 5.2, Tables 7-8: the multiple-weighting method against the hybrid ACO-PSO, average energy
# and time for 5, 10 and 20 pears: the electrical energy of the dynamics model (energy_wh: RoCR6 inertials, motors and
# idle power ASSUMED), the weighted joint cost (Ma's objective, weight x degrees) and the motion time (synchronised
# trapezoidal joint profiles, the pick segment at V1 / 10, Ma eq. 3) on the scenes of ma2023_tables4_6.
#   pickopt run embedded:ma2023_tables7_8 --out DIR && pickopt report DIR --group-by entry,problem.generate.fruits --metrics energy_wh,weighted_joint_cost,motion_time_s,distance_m
#
# ACO-PSO plans the order by tool travel, as Ma's hybrid does (its heuristic is 1/d_ij, section 4.1); each waypoint's
# IK branch is then the one with the least weighted joint travel (ties on distance are broken that way). The multiple
# weighting method plans order and branches on the weighted joint cost.
#
# What Ma report: the multiple weighting method saves 10.6 / 16.1 / 24.4 % energy and 12.0 / 14.4 / 22.6 % time over
# ACO-PSO for 5 / 10 / 20 pears. What we get (master seed 1, 5 scenes x 3 ACO-PSO runs): no saving: ACO-PSO's
# order with nearest branches has 338 / 671 / 1330 weight x degrees and 10.7 / 21.2 / 42.0 s of motion, multiple
# weighting 343 / 673 / 1330 and 10.9 / 21.4 / 42.2 s; energy 0.158 / 0.318 / 0.636 Wh (ACO-PSO) and 0.161 / 0.321 /
# 0.640 Wh (multiple weighting). Ma measured 1.354 / 2.235 / 2.820 Wh at the socket over 86.5 / 145.8 / 201.7 s: their
# times include the end-effector's work (about 10-17 s per pear) and the arm's electronics all along, which our
# motion-only plans (dwell 0) leave out; with Ma's times our 46 W idle power alone would give 1.1 / 1.9 / 2.6 Wh. Why: with one fixed drop-off every pear is a round trip from
# the same point, so the order barely changes either cost; what remains is the branch choice, which both make well
# here. Ma's savings must come from what differs in their experiment (their ACO-PSO runs are measured on the real arm,
# whose controller may not pick the nearest IK branch; their drop-off and tree geometry), which the paper does not
# give. The proven optimum (ma2023_tables4_6, exact) bounds how much any order could save.
name: ma2023-tables7-8
description: Ma 2023 Tables 7-8 (weighted joint cost and motion time), multiple weighting vs ACO-PSO ordering by tool travel
task: plan
problem:
  generate: {fruits: 5, shape: trellis, distance_m: 0.42, width_m: 0.5, rows: 3, row_spacing_m: 0.1, height_m: 0.2, jitter_m: 0.03, seed: 1}
  robot: rocr6
  approach: horizontal
  pre_pick_offset_m: 0.02
  drop_off_m: "0,-0.385,0.25"
  objective: joint-weighted
seed: 1
sweep: {grid: {problem.generate.fruits: [5, 10, 20], problem.generate.seed: [1, 2, 3, 4, 5]}}
entries:
  - label: ACO-PSO (order by tool travel)
    method: aco-pso
    runs: 3
    sweep: {list: [{problem.objective: distance-3d}]}
  - {label: multiple weighting, method: multi-weight}
