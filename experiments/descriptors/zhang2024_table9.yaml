# Zhang et al. 2024 (Agronomy 14, 80), section 5.4, Table 9: traverse time of two arms, random traversal vs simulated
# annealing per arm after the task allocation. Two AUBO-i5 arms 1 m apart, 4-10 fruits in their picking range on the
# plane 0.6 m up; the paper's arms move "directly to the next target point after reaching a target point from the
# initial pose" and only the motion time is recorded (Simulink, read from an oscilloscope).
#   pickopt run embedded:zhang2024_table9 --out DIR
#   pickopt report DIR --group-by entry,problem.generate.fruits --metrics time_s.R1,time_s.R2,makespan,proven_optimal
#
# Here: the embedded aubo_i5 (URDF kinematics, velocity limits; accelerations ASSUMED), reach by IK with the tool from
# below (Zhang Fig. 21b) and a 0.1 m pre-pick point, zhang-greedy allocation, each arm's tour by the sequencer alone
# (exact_max_fruits 0): `random` (a uniformly random order, Zhang's random traversal) or `sa`; the objective is the
# synchronised joint motion time (trapezoid profiles), no dwell. The proven-optimal allocation and tours (makespan,
# exact tours) beside them. Our tours return to the home configuration (closed, as every allocation method here);
# Zhang's end at the last fruit, so our times include one more move per arm. Five fruit sets per size, 3 runs each.
# makespan = the overall system time (the slower arm), time_s.R1 / R2 = each arm's.
#
# Zhang report (overall system, random -> SA): 13.85 -> 10.53 s (4 fruits), 18.97 -> 14.37 (6), 25.36 -> 18.55 (8),
# 30.94 -> 23.19 s (10): about 24-27 % shorter. What we get (master seed 1, 5 fruit sets x 3 runs): 5.73 -> 5.53 s
# (3.5 %), 7.90 -> 7.35 (6.9 %), 8.41 -> 7.85 (6.7 %), 11.75 -> 10.02 s (14.8 %); SA equals the proven optimum under
# the collision rule in every group (5.53, 7.35, 7.85, 10.02 s). Our times are shorter and the saving smaller: our
# moves are straight synchronised joint moves at the velocity limits with assumed accelerations (Zhang's are
# Simulink trajectories read from an oscilloscope) and 2-5 fruits per arm leave random orders little to lose. One
# fruit in one of the five sets of 8 and of 10 fruits lies outside both arms' IK reach (the unreachable column).
name: zhang2024-table9
description: Zhang 2024 Table 9, two-arm traverse times, random traversal vs SA per arm after allocation (AUBO-i5, motion time)
task: allocate
problem:
  generate: {fruits: 4, radius_m: 0.8, seed: 1}
  arms: 2
  spacing_m: 1
  reach: ik
  robot: aubo_i5
  approach: vertical-up
  pre_pick_offset_m: 0.1
  objective: time
  exact_max_fruits: 0
seed: 1
sweep: {grid: {problem.generate.fruits: [4, 6, 8, 10], problem.generate.seed: [1, 2, 3, 4, 5]}}
entries:
  - {label: random traversal, method: zhang-greedy, runs: 3, sweep: {list: [{problem.sequencer: random}]}}
  - {label: SA, method: zhang-greedy, runs: 3, sweep: {list: [{problem.sequencer: sa}]}}
  - {label: proven optimum (collision rule), method: makespan, sweep: {list: [{problem.exact_max_fruits: 12}]}}
