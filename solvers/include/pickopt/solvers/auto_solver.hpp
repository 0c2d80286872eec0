#pragma once
// `auto`: the sequencing solver for people who do not tune (issue 13). The rule, by problem size:
//   n <= exact_max_n                          held-karp: the proven optimum (2^n n states; under a millisecond at 12)
//   n <= prove_max_n (60; asymmetric: _asym)  bnb: its first incumbent is nearest neighbour + iterated local search
//                                             (at most 20 n kicks; symmetric: ending after max(20, n) kicks without a
//                                             better tour), then branch and bound until proven or out of time (then
//                                             the incumbent and its certified gap)
//   larger                                    `ls`: up to `trials` iterated local searches from distinct nearest-
//                                             neighbour starts (on asymmetric costs the first from the optimal
//                                             assignment patched into one route, Karp 1979; Lin-Kernighan on
//                                             symmetric closed tours, else 2-opt + Or-opt + Or-3opt; at most
//                                             kicks_per_node x n double-bridge kicks each, a trial ending after
//                                             max(100, stall_per_node x n) kicks without a better route; no further
//                                             trial once two end at the same cost) within 80 % of the time, then the
//                                             Held-Karp / assignment lower bound on what time is left: the certified
//                                             gap (or, opted in with proof_evaluations_per_node, on symmetric costs
//                                             up to proof_max_n: bnb from that route within an evaluation budget, a
//                                             proof or its bound)
// Without a time limit in the budget the run is bounded by default_time_s. Reproducible from the seed whenever no
// time limit cuts a phase short (evaluation budgets are honoured as by the solvers it calls).
#include "pickopt/solvers/solver.hpp"

namespace pickopt::solvers {

struct AutoOptions {
  int exact_max_n = 12;            ///< held-karp up to this many nodes
  int prove_max_n = 60;            ///< bnb up to this many nodes (symmetric costs; the issue asks proofs up to 60)
  int prove_max_n_asym = 60;       ///< bnb up to this many nodes (asymmetric costs: weaker bounds)
  int kicks_per_node = 10;         ///< iterated local search beyond prove_max_n: kicks per trial = this x n
  int trials = 3;                  ///< independent iterated local searches (distinct starts), the best kept
  int stall_per_node = 2;          ///< a trial ends after max(100, this x n) kicks without a better route (0 = never)
  int agree = 1;                   ///< 1: no further trial once two trials end at the same cost
  int proof_max_n = 250;           ///< beyond prove_max_n and up to this size: a bounded bnb attempt from the search's route
  int proof_evaluations_per_node = 0;  ///< that attempt's budget: this x n evaluations (0 = no attempt: lower_bound only)
  double default_time_s = 10;      ///< wall-time limit when the budget sets none
  static const OptionTable<AutoOptions>& table();
  void validate() const;
};

class AutoSolver final : public Solver {
 public:
  static constexpr const char* kName = "auto";
  static constexpr const char* kSummary =
      "the default: held-karp up to 12 nodes, bnb (proof or certified gap) up to 60 nodes, else up to 3 trials of `ls` "
      "(Lin-Kernighan or Or-3opt, at most 10 n kicks each, a trial ends after max(100, 2 n) kicks without a better "
      "route; on asymmetric costs the first trial starts from Karp's patched assignment; "
      "no third trial when two agree; within 80 % of the time) plus a lower bound for the gap";
  static Capabilities capabilities() { return {.asymmetric = true, .stochastic = true, .exact = true, .evaluation = kUnitDelegated}; }
  using Options = AutoOptions;
  explicit AutoSolver(Options o) : o_(validated(std::move(o))) {}
  SolverResult solve(const SequencingProblem& problem, const Budget& budget, Rng& rng) const override;

 private:
  Options o_;
};

}  // namespace pickopt::solvers
