# Zhang et al. 2024 (Agronomy 14, 80), section 4.2 (1), Table 2 and Fig. 16: SA's initial temperature Ts.
# The paper: "only the initial temperature was changed ... the number of iterations was set to 100, the cooling
# coefficient was 0.9, and the end temperature was 0.02. Twelve groups of temperatures were selected, and the
# simulated annealing program was run 10 times at each temperature."
#
# The 12 values of Ts. Fig. 16 is an image the text copy of the paper does not hold; the text names 100 (the worst
# group, the first on the axis), 1000 (Table 2), 1500 (where the improvement slows) and 3000 (where it stops, the
# value chosen). We take 100, 500 and then steps of 500 up to 5500: the four named values are on it, and it runs
# well past 3000 as the text's "after 3000 ... remained basically unchanged" needs.
#
# Two entries: the stopping rule the paper states (T < Tf only) and the stagnation stop with K = 9 (stop after 9
# consecutive temperatures without a better best). The paper's "cooling iteration times" (9-36 in Table 2, 32-178
# in Table 3, 10-133 in Table 4) cannot come from T < Tf alone (that is a fixed 103 steps at Ts = 1000 here, 81 at 100, 114 at 3000, whatever
# the run does; 1186 at alpha 0.99):
# the program stopped on an unprinted convergence rule. A run under a K-stagnation stop takes at least K steps, and
# the shortest printed run is 9 steps (Table 2, run 3): K = 9 is the largest K the printed tables allow.
#
# What the paper reports (Table 2, Ts = 1000, its own 20 pear positions): min 18.7174 m, mean 20.1665 m, std 0.8451,
# 25.7 cooling iterations on average, against 16.2242 m for its best route (Table 4): 24 % above its best on average.
# Fig. 16: mean and min fall as Ts grows, flatten from 1500, constant from 3000; std drops to 0 at the end.
#
# What we get (pickopt run embedded:zhang2024_table2 --out DIR; pickopt report DIR --layout zhang; master seed 1,
# fruit set seed 2024, whose proven optimum is 5.2379 m): under T < Tf the min is the optimum at every Ts and the
# mean is 0.4-4.8 % above it (5.259-5.487 m) with no trend in Ts, over 81-119 temperature steps (0.3-2 ms a run).
# With the stagnation stop K = 9 every run stops after 13.6-19.0 steps (mean), its best found at step 4.6-10,
# at 9.75-10.17 m on average (+86-94 %) and 8.2-9.6 m at best: it stops during the hot random walk.
#
# Why they differ: we do not have their 20 fruit positions (their best tour is 16.2 m, ours 5.24 m on 20 fruits
# uniform in the 0.8 m disc: compare ratios to the best and trends, not metres), nor their convergence rule, nor their
# move mix. Under T < Tf alone, M = 100 and alpha = 0.9 give 81-119 temperatures x 100 moves over this Ts range, and with a
# mean edge of ~0.3 m any Ts >= 100 is "hot": Ts hardly matters. Under the stagnation stop a hot start wastes the
# K temperatures on a random walk and stops early, as the paper's short, poor runs at Ts = 1000 suggest.
# But the paper's Table 4 runs (10-133 steps within 0.2 % of its best) cannot come from this rule on our
# temperature scale either: with moves changing the tour by ~0.01-0.5 m nearly every move is accepted until T falls
# to ~1, which takes ~800 temperatures from 3000 at alpha 0.99; a run of 10-133 steps is still hot. Their rule or
# their cost scale (units) differs from ours; K = 9 is kept as the value the printed counts imply, and the T < Tf
# entry is the one to compare trends with.
name: zhang2024-table2
description: Zhang Table 2 / Fig. 16, SA initial temperature Ts (M 100, alpha 0.9, Tf 0.02), 20 fruits, T < Tf vs stagnation stop K = 9
problem:
  generate: {fruits: 20, radius_m: 0.8, height_m: 0.6, seed: 2024}
  objective: distance-2d
  end: closed
seed: 1
sweep:
  grid:
    Ts: [100, 500, 1000, 1500, 2000, 2500, 3000, 3500, 4000, 4500, 5000, 5500]
entries:
  - label: SA (T < Tf)
    solver: sa
    runs: 10
    set: {M: 100, alpha: 0.9, Tf: 0.02, stagnation: 0}
  - label: SA (stagnation K = 9)
    solver: sa
    runs: 10
    set: {M: 100, alpha: 0.9, Tf: 0.02, stagnation: 9}
