#pragma once
// Exact sequencing solvers: `held-karp` (dynamic programming over subsets, Held & Karp 1962; Bellman 1962)
// and `bnb` (branch and bound: Held–Karp 1-tree Lagrangian bounds with Volgenant–Jonker edge branching for
// symmetric costs; assignment bounds with Carpaneto–Toth subtour branching for asymmetric costs). Both accept
// asymmetric costs, open paths and fixed start/end; both return proven optima with lower_bound = cost when
// they finish, and `bnb` returns the best route and its proven gap when the budget stops it first.
#include <string>
#include <vector>

#include "pickopt/core/options.hpp"
#include "pickopt/solvers/solver.hpp"

namespace pickopt::solvers {

struct HeldKarpOptions {
  int max_n = 22;               ///< refuse larger problems (the table holds 2^n * n costs)
  double max_memory_gib = 1.0;  ///< refuse when the table would need more memory than this
  static const OptionTable<HeldKarpOptions>& table();
  void validate() const;
};

/// O(2^n n^2) time, 2^n n memory: dp[S][j] = cheapest path from the start through the set S ending at j.
class HeldKarpSolver final : public Solver {
 public:
  static constexpr const char* kName = "held-karp";
  static constexpr const char* kSummary = "exact dynamic programming over subsets (Held & Karp 1962), n <= max_n";
  static Capabilities capabilities() { return {.asymmetric = true, .stochastic = false, .exact = true, .evaluation = kUnitDpState}; }
  using Options = HeldKarpOptions;
  explicit HeldKarpSolver(Options options) : options_(validated(std::move(options))) {}
  SolverResult solve(const SequencingProblem& problem, const Budget& budget, Rng& rng) const override;
  /// Number of dp entries (2^m * m, m = nodes besides a fixed origin) and bytes for a problem.
  static double table_entries(const SequencingProblem& problem);
  static double table_bytes(const SequencingProblem& problem);

 private:
  Options options_;
};

struct BranchAndBoundOptions {
  int root_iterations = 0;        ///< subgradient iterations at the root; 0 = automatic (50 n within [300, 10000])
  int node_iterations = 0;        ///< subgradient iterations at other nodes; 0 = automatic (max(60, 2 n))
  int kicks = 0;                  ///< iterated-local-search kicks for the first upper bound; 0 = automatic (20 n)
  bool eliminate = true;          ///< reduced-cost elimination / fixing of edges (cannot change the optimum found)
  std::string branching = "best"; ///< child order: "best" (smallest bound first) or "natural"
  std::string asymmetric_bound = "auto";  ///< "assignment", "1-tree" (symmetric transform) or "auto"
  double default_time_s = 60;     ///< wall-time limit when the budget sets none (0 = search until proven)
  static const OptionTable<BranchAndBoundOptions>& table();
  void validate() const;
};

class BranchAndBoundSolver final : public Solver {
 public:
  static constexpr const char* kName = "bnb";
  static constexpr const char* kSummary =
      "exact branch and bound: Held-Karp 1-tree bounds; asymmetric: assignment or 2n-transform 1-tree bounds; gap on a limit";
  static Capabilities capabilities() { return {.asymmetric = true, .stochastic = true, .exact = true, .evaluation = kUnitBound}; }
  using Options = BranchAndBoundOptions;
  explicit BranchAndBoundSolver(Options options) : options_(validated(std::move(options))) {}
  SolverResult solve(const SequencingProblem& problem, const Budget& budget, Rng& rng) const override;
  /// The same search with `route` (a valid route of `problem`) as its first incumbent instead of the solver's own
  /// iterated local search; for callers that already hold a good route (`auto`).
  SolverResult solve_from(const SequencingProblem& problem, const Budget& budget, Rng& rng, const std::vector<int>& route) const;

 private:
  SolverResult search(const SequencingProblem& problem, const Budget& budget, Rng& rng, const std::vector<int>* route) const;
  Options options_;
};

}  // namespace pickopt::solvers
