# The `auto` solver (issue 13) at its defaults on TSPLIB: the 16 symmetric instances with proven optima as closed tours
# (optima.csv), and the open paths of open_path_optima.csv (start 1, free end or the fixed end listed there; Concorde's
# proven path lengths). Every row carries gap_to_optimum, the certified lower bound and gap_to_bound; auto's own proofs
# (bnb up to 60 nodes) show as proven_optimal. The issue's targets: gap <= 0.5 % everywhere, proven for n <= 60, and for
# n <= 200 a whole-process wall time at most LKH-3's (runtime_s here is the solver's time; for the whole process and the
# LKH-3 comparison run scripts/auto-vs-lkh.sh, which reads the LKH-3 times recorded in open_path_optima.csv and times
# an `LKH` on the PATH when there is one).
#   pickopt run embedded:auto_tsplib --out DIR && pickopt report DIR --group-by instance,problem.end --metrics cost,gap_to_optimum,gap_to_bound,runtime_s
# ${PICKOPT_DATA} is the reference data folder: the environment variable, else ../shared/data (from the working
# directory).
name: auto-tsplib
description: auto at its defaults on TSPLIB closed tours and open paths with proven optima (gap to the optimum and to the bound)
problem:
  instance: ${PICKOPT_DATA}/tsplib/att48.tsp
  end: closed
seed: 1
budget: {max_time_s: 10}
sweep:
  list:
    - {problem.instance: "${PICKOPT_DATA}/tsplib/att48.tsp", problem.end: closed}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/eil51.tsp", problem.end: closed}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/berlin52.tsp", problem.end: closed}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/st70.tsp", problem.end: closed}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/eil76.tsp", problem.end: closed}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/kroA100.tsp", problem.end: closed}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/ch150.tsp", problem.end: closed}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/kroA200.tsp", problem.end: closed}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/a280.tsp", problem.end: closed}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/lin318.tsp", problem.end: closed}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/pr439.tsp", problem.end: closed}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/pcb442.tsp", problem.end: closed}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/d493.tsp", problem.end: closed}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/u574.tsp", problem.end: closed}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/rat783.tsp", problem.end: closed}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/pr1002.tsp", problem.end: closed}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/eil51.tsp", problem.start: "1", problem.end: "free"}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/eil51.tsp", problem.start: "1", problem.end: "51"}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/berlin52.tsp", problem.start: "1", problem.end: "free"}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/berlin52.tsp", problem.start: "1", problem.end: "52"}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/st70.tsp", problem.start: "1", problem.end: "free"}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/st70.tsp", problem.start: "1", problem.end: "70"}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/eil76.tsp", problem.start: "1", problem.end: "free"}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/eil76.tsp", problem.start: "1", problem.end: "76"}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/kroA100.tsp", problem.start: "1", problem.end: "free"}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/kroA100.tsp", problem.start: "1", problem.end: "100"}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/ch150.tsp", problem.start: "1", problem.end: "free"}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/ch150.tsp", problem.start: "1", problem.end: "150"}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/kroA200.tsp", problem.start: "1", problem.end: "free"}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/kroA200.tsp", problem.start: "1", problem.end: "200"}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/a280.tsp", problem.start: "1", problem.end: "free"}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/a280.tsp", problem.start: "1", problem.end: "280"}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/lin318.tsp", problem.start: "1", problem.end: "free"}
    - {problem.instance: "${PICKOPT_DATA}/tsplib/lin318.tsp", problem.start: "1", problem.end: "318"}
entries:
  - {solver: auto, bound: true}
