# Ma et al. 2023 (Agriculture 13, 1923), section 6, eq. 7 and Table 9: each joint's outer- and inner-rotor loss ratio
# S = accumulated rotation / life angle for a picking task (life 1000 h; inner 1000 rpm, outer 30 rpm: life angles
# 2.16e10 and 6.48e8 deg), in percent as the paper prints them.
#   pickopt run embedded:ma2023_table9 --out DIR && pickopt report DIR --group-by entry,problem.generate.fruits \
#     --metrics wear.J1.outer_loss_pct,wear.J2.outer_loss_pct,wear.J3.outer_loss_pct,wear.J4.outer_loss_pct,wear.J5.outer_loss_pct,wear.J6.outer_loss_pct
#   pickopt plan ... --format json > plan.json && pickopt wear --ledger wear.json --add plan.json   # the ledger
#
# Ma's Table 9 (percent): outer 5.394e-4, 8.488e-4, 1.532e-3, 1.263e-3, 3.807e-4, 1.434e-3; inner 1.618e-2, 2.546e-2,
# 4.596e-2, 3.763e-2, 1.142e-2, 4.302e-2. The inner ratios are 30x the outer ones while the life angles differ by 33.3x:
# the inner rotor turns 1000 x the output (papers README), not a gear ratio the paper gives. The entry "Ma's factor"
# uses that 1000; the default takes each joint's gear ratio (RoCR6: 101, ASSUMED), so its inner ratios are ~10x lower.
# What we get (20 pears, 3 scenes, outer, percent): 5.37e-4, 1.00e-4, 1.19e-4, 5.30e-4, 1.06e-4, 4.51e-4; with Ma's
# factor the inner J1 ratio is 1.61e-2 (Ma: 1.618e-2). Joint 1 matches Ma's to 1 % (about 3500 deg of base rotation for
# 20 pears, so Table 9 is plausibly their 20-pear task); joints 2-6 turn 3-13x less here, because our stand-in arm and
# pear wall keep the shoulder, elbow and wrist close to one posture while Ma's joints swing over [-150, 150] deg
# (Figs. 11-13). Same quantity, different arm and scenes: compare magnitudes and which joints wear most, not digits.
name: ma2023-table9
description: Ma 2023 Table 9, rotor loss ratios per joint of multiple-weighting plans for 5/10/20 pears (ROCR6, fixed drop-off)
task: plan
problem:
  generate: {fruits: 20, shape: trellis, distance_m: 0.42, width_m: 0.5, rows: 3, row_spacing_m: 0.1, height_m: 0.2, jitter_m: 0.03, seed: 1}
  robot: rocr6
  approach: horizontal
  pre_pick_offset_m: 0.02
  drop_off_m: "0,-0.385,0.25"
  objective: joint-weighted
seed: 1
sweep: {grid: {problem.generate.fruits: [5, 10, 20], problem.generate.seed: [1, 2, 3]}}
entries:
  - {label: multiple weighting (gear ratio), method: multi-weight}
  - label: multiple weighting (Ma's factor 1000)
    method: multi-weight
    sweep: {list: [{problem.wear_inner_factor: 1000}]}
