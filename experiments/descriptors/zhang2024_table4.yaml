# Zhang et al. 2024 (Agronomy 14, 80), section 4.2 (3), Table 4 and Fig. 18: SA's cooling coefficient alpha.
# The paper: "the initial temperature was set to 3000, the iteration number of each temperature was 150, and the end
# temperature was 0.02. Twelve groups of cooling coefficient were selected ... run 10 times at each."
#
# The 12 values of alpha. Fig. 18 is an image the text copy does not hold; the text names 0.99 (Table 4, the value
# chosen) and says that beyond 0.99 the results no longer improve, so values above 0.99 were tried. We take 0.90 to
# 0.99 in steps of 0.01 (0.9 is the value Tables 2 and 3 hold fixed) and 0.995, 0.999 beyond.
#
# Two entries: T < Tf only (the stated rule) and the stagnation stop K = 9 (see zhang2024_table2.yaml for why 9).
#
# What the paper reports (Table 4, alpha = 0.99): min 16.2242 m, mean 16.2625 m, std 0.0571, 70.9 cooling iterations
# on average (10-133, where T < Tf alone gives 1186 at 0.99); 7 of 10 runs within 0.1 % of the best.
# Fig. 18: mean and min fall as alpha grows and agree from 0.99 on.
#
# What we get (pickopt run embedded:zhang2024_table4 --out DIR; pickopt report DIR --layout zhang; optimum of our
# fruit set 5.2379 m): under T < Tf the mean is 5.311 m at 0.9 (+1.4 %), 5.248-5.253 at 0.91-0.92, and the optimum
# in all 10 runs from 0.93 on (one miss at 0.96); the steps grow as log(Tf/Ts)/log(alpha): 114 at 0.9, 1186 at 0.99,
# 11913 at 0.999, and the time with them (0.5 ms to 74 ms a run). The paper's trend (better as alpha grows, flat
# from 0.99) is reproduced, saturating earlier on our fruit set. With the stagnation stop K = 9: 15-20 steps,
# 9.57-10.08 m on average (+83-92 %) at every alpha.
#
# Why they differ: other fruit positions (compare ratios), an unprinted stopping rule (K = 9 stagnation stops
# every run while it is still hot on our cost scale: see zhang2024_table2.yaml) (at 0.99 T < Tf runs 1186
# temperatures, against the paper's 10-133), MATLAB's speed.
name: zhang2024-table4
description: Zhang Table 4 / Fig. 18, SA cooling coefficient alpha (Ts 3000, M 150, Tf 0.02), 20 fruits, T < Tf vs stagnation stop K = 9
problem:
  generate: {fruits: 20, radius_m: 0.8, height_m: 0.6, seed: 2024}
  objective: distance-2d
  end: closed
seed: 1
sweep:
  grid:
    alpha: [0.9, 0.91, 0.92, 0.93, 0.94, 0.95, 0.96, 0.97, 0.98, 0.99, 0.995, 0.999]
entries:
  - label: SA (T < Tf)
    solver: sa
    runs: 10
    set: {Ts: 3000, M: 150, Tf: 0.02, stagnation: 0}
  - label: SA (stagnation K = 9)
    solver: sa
    runs: 10
    set: {Ts: 3000, M: 150, Tf: 0.02, stagnation: 9}
