name: att48-heuristics
description: "heuristics on att48 with a time budget"
problem:
  instance: ../shared/data/tsplib/att48.tsp
  start: "1"
  end: free
seed: 42
budget:
  max_evaluations: 1000000
  max_time_s: 2.5
entries:
  - label: aco
    solver: aco-pso
    runs: 3
    set:
      swarm: 30
      ants: 0
      alpha: 1
      beta: 5
      rho: 0.5
      Q: 100
      polish: none
  - label: 2opt
    solver: 2opt
    bound: true
  - {solver: oropt}
  - {solver: nearest, set: {starts: 0}}
  - {solver: held-karp, set: {max_n: 20, max_memory_gib: 1.5}}
