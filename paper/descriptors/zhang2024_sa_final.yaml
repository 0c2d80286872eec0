# The paper's convergence and route figures (Zhang et al. 2024 Figs. 19, 20 and 24): SA at the parameters the paper
# settles on (section 4.2: Ts 3000, M 150, alpha 0.99, Tf 0.02) on the scenario of Tables 2-4 (20 fruits uniform in
# the 0.8 m picking disc, 2-D distances, closed tour), under the stopping rule the paper states (T < Tf) and under
# the stagnation stop K = 9 (see experiments/descriptors/zhang2024_table2.yaml for why K = 9), and random traversal
# as the order before optimisation (Zhang Table 6: random traversal vs SA). Every run keeps its convergence trace
# (every improvement of the best: evaluations, time, cost) and its route (labels and coordinates in visiting
# order) for `pickopt plot convergence` and `pickopt plot route` (paper/regenerate.cmake).
name: zhang2024-sa-final
description: SA at Zhang's final parameters (Ts 3000, M 150, alpha 0.99, Tf 0.02) vs random traversal, 20 fruits, with traces and routes
problem:
  generate: {fruits: 20, radius_m: 0.8, height_m: 0.6, seed: 2024}
  objective: distance-2d
  end: closed
seed: 1
outputs: {trace: true, route: true}
entries:
  - {label: random traversal, solver: random, runs: 10}
  - label: SA (T < Tf)
    solver: sa
    runs: 10
    set: {Ts: 3000, M: 150, alpha: 0.99, Tf: 0.02, stagnation: 0}
  - label: SA (stagnation K = 9)
    solver: sa
    runs: 10
    set: {Ts: 3000, M: 150, alpha: 0.99, Tf: 0.02, stagnation: 9}
