// Registration of the heuristic solvers (one line per solver; see solvers/README.md).
#include "pickopt/solvers/heuristics.hpp"

namespace pickopt::solvers {

void register_heuristic_solvers(SolverRegistry& r) {
  r.add<RandomSolver>();
  r.add<NearestSolver>();
  r.add<SaSolver>();
  r.add<AcoPsoSolver>();
  r.add<TwoOptSolver>();
  r.add<OrOptSolver>();
  r.add<LsSolver>();
}

}  // namespace pickopt::solvers
