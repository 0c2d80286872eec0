# Ma et al. 2023 (Agriculture 13, 1923), section 5.1, Tables 4-6 and Figs. 11-13: the multiple-weighting method's
# picking order and per-round weights for 5, 10 and 20 pears (ROCR6 arm, one fixed drop-off, start at all zeros,
# every pose with its IK branches; weights = rated power / 1000 W, Table 3).
#   pickopt run embedded:ma2023_tables4_6 --out DIR && pickopt report DIR --group-by entry,problem.generate.fruits
#   pickopt report DIR --layout rounds            # Tables 4-6: per multiple-weighting run, round, fruit, weight, total
#   pickopt plan --robot rocr6 --fruits F.csv --solver multi-weight   # one scene's per-round table (Tables 4-6's layout)
#
# We do not have Ma's pear coordinates (Fig. 8 shows them only as a picture) nor the RoCR6's geometry (core/robots/
# rocr6.yaml: an assumed UR-like layout with Ma's L = 980 mm and 720 mm reach). The scenes here are pears on a model
# tree in front of the arm: a trellis-like wall 0.42 m in front of the base, three rows 0.1 m apart from 0.2 m up,
# 0.5 m wide, jittered by 3 cm; the drop-off 0.385 m from the base axis (Ma 3.2; its height, 1.05 m above the ground,
# depends on a mounting height the paper does not give: 0.25 m above the base here). Five scenes per size.
#
# What Ma report: per-round weights of 100-139 (5 pears), 46-166 (10), 87-186 (20) in weight x degrees; the weight of a
# round is not always above the previous one (Table 6: pears 16, 19, 9, 11). What we get (master seed 1): about 70 per
# round (5 pears: 343 +- 18 in all), and the same non-monotone rounds. Our rounds are smaller because our drop-off and
# pears are closer together than Ma's (their joint ranges span [-150, 150] deg, Figs. 11-13). Compare orders of magnitude
# and the method's behaviour, not the numbers.
#
# Beyond the paper: the greedy's order with exact branches (multi-weight+dp) and the proven optimum over every order and
# branch (exact; n = 20 needs max_n 20: about 2.5 s and 0.1 GiB). With one fixed drop-off the order hardly matters (the
# arm returns to the same drop-off after every pear): the greedy is 2.1 / 1.0 / 0.4 % above the optimum for 5 / 10 / 20
# pears on these scenes (343.1 vs 336.1, 673.4 vs 666.7, 1330.2 vs 1324.9 weight x degrees), and exact branches on its
# order change nothing here.
name: ma2023-tables4-6
description: Ma 2023 Tables 4-6, multiple weighting on 5/10/20 pears (ROCR6, fixed drop-off) vs exact branches vs the proven optimum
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
  - {label: multiple weighting, method: multi-weight}
  - {label: multiple weighting + exact branches, method: multi-weight+dp}
  - {label: proven optimum, method: exact, set: {max_n: 20}}
