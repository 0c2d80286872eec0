// The built-in solvers: adding a solver is one new file pair and one line in its family's
// registration function (solvers/README.md).
#include "pickopt/solvers/solver.hpp"

namespace pickopt::solvers {

void register_heuristic_solvers(SolverRegistry& r);  // solvers/src/heuristics_registry.cpp
void register_exact_solvers(SolverRegistry& r);      // solvers/src/exact_registry.cpp

const SolverRegistry& SolverRegistry::builtin() {
  static const SolverRegistry registry = [] {
    SolverRegistry r;
    register_heuristic_solvers(r);
    register_exact_solvers(r);
    return r;
  }();
  return registry;
}

}  // namespace pickopt::solvers
