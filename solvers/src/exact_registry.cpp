// Registration of the exact solvers (one line each; see solvers/README.md).
#include "pickopt/solvers/auto_solver.hpp"
#include "pickopt/solvers/exact.hpp"

namespace pickopt::solvers {

void register_exact_solvers(SolverRegistry& r) {
  r.add<HeldKarpSolver>();
  r.add<BranchAndBoundSolver>();
  r.add<AutoSolver>();  // the default of `pickopt solve` (auto_solver.hpp)
}

}  // namespace pickopt::solvers
