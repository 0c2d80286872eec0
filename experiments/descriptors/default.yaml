# The default pickopt experiment (what `pickopt` runs with no arguments).
# Zhang et al. 2024 setting: 20 fruits uniform in the arm's 0.8 m picking disc on the plane 0.6 m above
# the vehicle (section 4.1), Euclidean 2-D distances (z ignored, section 4.2), closed tour.
# Random traversal (Table 6 baseline) vs SA at the paper's final parameters (10 runs: min/mean/std as in
# Tables 2-4) vs nearest neighbour + local search vs the proven optimum (branch and bound).
name: zhang2024-default
description: random traversal vs SA (Zhang defaults) vs NN + local search vs proven optimum, 20 fruits
problem:
  generate: {fruits: 20, radius_m: 0.8, height_m: 0.6, seed: 2024}
  objective: distance-2d
  end: closed
seed: 1
reference: proven optimum
entries:
  - {label: random traversal, solver: random, runs: 10}
  - {label: SA (Zhang defaults), solver: sa, runs: 10, set: {Ts: 3000, Tf: 0.02, alpha: 0.99, M: 150}}
  - {label: nearest neighbour + local search, solver: ls, runs: 1}
  - {label: proven optimum, solver: bnb, runs: 1}
