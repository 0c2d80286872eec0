# Zhang et al. 2024 (Agronomy 14, 80), section 4.2 (2), Table 3 and Fig. 17: SA's moves per temperature M.
# The paper: "the initial temperature was set to 3000, the cooling coefficient was 0.9, and the end temperature was
# 0.02. Twelve groups of iteration numbers were selected ... run 10 times at each iteration number."
#
# The 12 values of M. Fig. 17 is an image the text copy does not hold; the text names 100 (Table 3) and 150 (where
# the improvement stops, the value chosen) and says small M is clearly worse. We take steps of 25 from 25 to 300:
# both named values are on it, and it doubles 150 to show the plateau.
#
# Two entries: T < Tf only (the stated rule) and the stagnation stop K = 9 (see zhang2024_table2.yaml for why 9).
#
# What the paper reports (Table 3, M = 100): min 16.2374 m, mean 16.7048 m, std 0.4557, 116.1 cooling iterations on
# average (32-178), running time growing with them (4.3-8.9 s); its best route is 16.2242 m (Table 4): mean 3 % above.
# Fig. 17: mean and min fall with M and stop improving at 150.
#
# What we get (pickopt run embedded:zhang2024_table3 --out DIR; pickopt report DIR --layout zhang; optimum of our
# fruit set 5.2379 m): under T < Tf (always 114 steps) the mean falls from 5.963 m at M = 25 (+13.8 %) to 5.549
# (50), 5.473 (75), 5.346 (100, +2.1 %) and reaches the optimum in all 10 runs at M = 125 and 150, then stays within
# 0-1.1 % of it up to 300; the min is the optimum from M = 50 on. The paper's trend (better up to 150, flat after)
# is reproduced. With the stagnation stop K = 9: 13-19 steps, 9.57-10.41 m on average (+83-99 %) at every M.
#
# Why they differ: other fruit positions (compare ratios), an unprinted stopping rule (K = 9 stagnation stops
# every run while it is still hot on our cost scale: see zhang2024_table2.yaml), MATLAB's speed (4-9 s per run
# against our milliseconds). Note that 178 > 114 (the T < Tf step count at alpha 0.9 from 3000): the paper's count
# cannot be temperature steps of the rule it states at all; it may count something else (e.g. accepted
# improvements), which we cannot reconstruct.
name: zhang2024-table3
description: Zhang Table 3 / Fig. 17, SA moves per temperature M (Ts 3000, alpha 0.9, Tf 0.02), 20 fruits, T < Tf vs stagnation stop K = 9
problem:
  generate: {fruits: 20, radius_m: 0.8, height_m: 0.6, seed: 2024}
  objective: distance-2d
  end: closed
seed: 1
sweep:
  grid:
    M: [25, 50, 75, 100, 125, 150, 175, 200, 225, 250, 275, 300]
entries:
  - label: SA (T < Tf)
    solver: sa
    runs: 10
    set: {Ts: 3000, alpha: 0.9, Tf: 0.02, stagnation: 0}
  - label: SA (stagnation K = 9)
    solver: sa
    runs: 10
    set: {Ts: 3000, alpha: 0.9, Tf: 0.02, stagnation: 9}
