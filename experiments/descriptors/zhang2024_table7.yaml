# Zhang et al. 2024 (Agronomy 14, 80), section 5.3, Table 7: task allocation for two arms. Two AUBO-i5 arms 1 m apart
# on the vehicle, each picking the disc of 0.8 m radius on the plane 0.6 m above it (section 4.1); 5-50 fruits
# uniform in the union of the discs; the regions P1 (arm 1 only), P2 (arm 2 only), P3 (both) and each arm's task
# volume under the paper's rule (zhang-greedy: a single-arm region to its arm, the shared region whole to the arm with
# the least volume so far). Beside it: balanced-fruit (single shared fruits, least largest volume, exact) and makespan
# (allocation and tours together, least longest closed tour from each arm's home, proven), under the paper's collision
# rule (regions whole, the default) and with regions split fruit by fruit (sharing: fruit).
#   pickopt run embedded:zhang2024_table7 --out DIR
#   pickopt report DIR --group-by entry,problem.generate.fruits --metrics region.R1,region.R2,region.R1+R2,volume.R1,volume.R2,volume_spread,makespan,reduction_vs_greedy_pct,proven_optimal
#
# Columns: region.R1 = P1, region.R2 = P2, region.R1+R2 = P3; volume.R1/R2 = the arms' task volumes (fruits);
# makespan = the longest arm's closed tour on the plane (m; the paper prints no distances or times for Table 7);
# reduction_vs_greedy_pct = how much shorter than zhang-greedy's on the same fruits. Ten fruit sets per size (the paper
# shows one drawing per size, positions not printed, so only the behaviour can be compared: regions by the reach
# geometry, volumes within a few fruits of each other). zhang-greedy's tours are held-karp optima up to 12 fruits and
# `ls` beyond, so at 30+ fruits part of the reduction is the tours'.
#
# What we get (master seed 1, 10 fruit sets per size, 0.7 s in all): P3 holds 15 % of the fruits (0.6 of 5 ... 7.1 of
# 50; the lens is 15 % of the union's area), as in Zhang's table (3 of 5 ... 8 of 50, one drawing each). The greedy
# keeps the volumes within 1.8-5.2 fruits on average (Zhang: 0-4); balanced-fruit within 1.2-2.2, but its makespan is
# no better (-4.7 ... +1.7 %: even volumes are not even tours). makespan proves every instance; under the collision rule
# it is 0-2.8 % shorter than the greedy on average, sharing fruits 2.9 % (10 fruits) to 7.3 % (50 fruits).
name: zhang2024-table7
description: Zhang 2024 Table 7, task allocation for two arms (1 m apart, 0.8 m disc reach, plane 0.6 m)
task: allocate
problem:
  generate: {fruits: 5, radius_m: 0.8, seed: 1}
  arms: 2
  spacing_m: 1
  reach: disc
  reach_radius_m: 0.8
seed: 1
sweep: {grid: {problem.generate.fruits: [5, 10, 20, 30, 40, 50], problem.generate.seed: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]}}
entries:
  - {label: Zhang greedy, method: zhang-greedy}
  - {label: balanced fruit, method: balanced-fruit}
  - {label: makespan (regions), method: makespan}
  - {label: makespan (fruits), method: makespan, set: {sharing: fruit}}
