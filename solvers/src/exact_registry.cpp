// Registration of the exact solvers (one line each; see solvers/README.md).
#include "pickopt/solvers/exact.hpp"

namespace pickopt::solvers {

void register_exact_solvers(SolverRegistry& r) {
  r.add<HeldKarpSolver>();
  r.add<BranchAndBoundSolver>();
}

}  // namespace pickopt::solvers
