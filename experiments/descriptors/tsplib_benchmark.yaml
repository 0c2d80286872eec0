# The TSPLIB solver benchmark: every shipped solver on the 16 symmetric TSPLIB instances with proven optima
# (shared/data/tsplib, Reinelt's optimal tour lengths), closed tours. Each row carries the cost, the proven optimum
# and gap_to_optimum (looked up in optima.csv beside the instance), the certified lower bound (1-tree with
# subgradient ascent) and gap_to_bound, runtime and evaluations. Gaps are (cost - reference) / reference.
#   pickopt run embedded:tsplib_benchmark --out DIR && pickopt report DIR --group-by instance,entry --metrics cost,gap_to_optimum,gap_to_bound,runtime_s
# `pickopt bench` builds this descriptor from its options (solvers, instances, runs, budget) and runs it the same way.
# ${PICKOPT_DATA} is the reference data folder: the environment variable, else ../shared/data (from the working
# directory).
name: tsplib-benchmark
description: every solver on the TSPLIB instances with proven optima (gap to the optimum and to the lower bound)
problem:
  instance: ${PICKOPT_DATA}/tsplib/att48.tsp
  end: closed
seed: 1
budget: {max_time_s: 10}
sweep:
  grid:
    problem.instance:
      - ${PICKOPT_DATA}/tsplib/att48.tsp
      - ${PICKOPT_DATA}/tsplib/eil51.tsp
      - ${PICKOPT_DATA}/tsplib/berlin52.tsp
      - ${PICKOPT_DATA}/tsplib/st70.tsp
      - ${PICKOPT_DATA}/tsplib/eil76.tsp
      - ${PICKOPT_DATA}/tsplib/kroA100.tsp
      - ${PICKOPT_DATA}/tsplib/ch150.tsp
      - ${PICKOPT_DATA}/tsplib/kroA200.tsp
      - ${PICKOPT_DATA}/tsplib/a280.tsp
      - ${PICKOPT_DATA}/tsplib/lin318.tsp
      - ${PICKOPT_DATA}/tsplib/pr439.tsp
      - ${PICKOPT_DATA}/tsplib/pcb442.tsp
      - ${PICKOPT_DATA}/tsplib/d493.tsp
      - ${PICKOPT_DATA}/tsplib/u574.tsp
      - ${PICKOPT_DATA}/tsplib/rat783.tsp
      - ${PICKOPT_DATA}/tsplib/pr1002.tsp
entries:
  - {solver: nearest, bound: true}
  - {solver: 2opt, bound: true}
  - {solver: oropt, bound: true}
  - {solver: ls, bound: true}
  - {solver: sa, bound: true}
  - {solver: aco-pso, bound: true}
  - {solver: bnb, bound: true}
