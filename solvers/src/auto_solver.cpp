// `auto` (auto_solver.hpp): a size rule over held-karp, bnb and iterated local search, with a certified gap.
#include "pickopt/solvers/auto_solver.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "pickopt/core/gap.hpp"
#include "pickopt/solvers/bounds.hpp"
#include "pickopt/solvers/exact.hpp"
#include "pickopt/solvers/heuristics.hpp"

namespace pickopt::solvers {

const OptionTable<AutoOptions>& AutoOptions::table() {
  static const OptionTable<AutoOptions> t = [] {
    OptionTable<AutoOptions> o;
    o.integer("exact_max_n", &AutoOptions::exact_max_n, 0, 20, "held-karp (proven optimum) up to this many nodes");
    o.integer("prove_max_n", &AutoOptions::prove_max_n, 0, 100000, "bnb (proof, or the certified gap on the time limit) up to this many nodes, symmetric costs");
    o.integer("prove_max_n_asym", &AutoOptions::prove_max_n_asym, 0, 100000, "the same for asymmetric costs");
    o.integer("kicks_per_node", &AutoOptions::kicks_per_node, 0, 1000000,
              "iterated local search beyond prove_max_n: double-bridge kicks per node and trial (measured: LK "
              "stagnates after about 10 n kicks; independent trials then help more than further kicks)");
    o.integer("trials", &AutoOptions::trials, 1, 1000, "independent iterated local searches from distinct starts, the best kept");
    o.integer("stall_per_node", &AutoOptions::stall_per_node, 0, 1000000,
              "a trial ends after max(100, stall_per_node x n) consecutive kicks without a better route (0 = never)");
    o.integer("agree", &AutoOptions::agree, 0, 1, "1 = no further trial once two trials end at the same cost");
    o.integer("proof_max_n", &AutoOptions::proof_max_n, 0, 100000,
              "with proof_evaluations_per_node > 0: the largest symmetric problem that gets the bnb attempt");
    o.integer("proof_evaluations_per_node", &AutoOptions::proof_evaluations_per_node, 0, 100000000,
              "beyond prove_max_n: bnb from the search's route within this many evaluations per node, for a proof or "
              "its certified bound (0 = the lower bound only; measured with 50: 120 fruits in bunches and 200 along "
              "trellis wires proven in 4-5 thousand evaluations, +0.02-0.1 s; uniform random 100-200 nodes +0.07-0.2 s "
              "without a proof, a 0.2 % tighter bound)");
    o.real("default_time_s", &AutoOptions::default_time_s, o.open(0), o.closed(1e7), "wall-time limit, s, when the budget sets none");
    return o;
  }();
  return t;
}

void AutoOptions::validate() const {}

SolverResult AutoSolver::solve(const SequencingProblem& p, const Budget& budget, Rng& rng) const {
  const auto t0 = std::chrono::steady_clock::now();
  Budget b = budget;
  if (b.max_time_s <= 0) b.max_time_s = o_.default_time_s;
  const int n = static_cast<int>(p.n);
  SolverResult r;
  std::string rule;
  if (n <= o_.exact_max_n) {
    rule = fmt::format("held-karp (n = {} <= exact_max_n {})", n, o_.exact_max_n);
    r = HeldKarpSolver(HeldKarpOptions{}).solve(p, b, rng);
  } else if (n <= (p.symmetric ? o_.prove_max_n : o_.prove_max_n_asym)) {
    rule = fmt::format("bnb (n = {} <= {} {})", n, p.symmetric ? "prove_max_n" : "prove_max_n_asym", p.symmetric ? o_.prove_max_n : o_.prove_max_n_asym);
    BranchAndBoundOptions bo;
    bo.default_time_s = b.max_time_s;
    r = BranchAndBoundSolver(bo).solve(p, b, rng);
  } else {
    Budget search = b;  // the search takes at most 80 % of the time, the bound what is left
    search.max_time_s = 0.8 * b.max_time_s;
    LocalSearchOptions lo;
    lo.starts = o_.trials;
    lo.kicks = static_cast<int>(std::min<long long>(static_cast<long long>(o_.kicks_per_node) * n, 100000000));
    if (o_.stall_per_node > 0)
      lo.stall = static_cast<int>(std::min<long long>(std::max<long long>(100, static_cast<long long>(o_.stall_per_node) * n), 100000000));
    lo.agree = o_.agree;
    if (!p.symmetric) lo.init = "assignment";  // the first trial from Karp's patched assignment (local_search.cpp)
    r = solve_local_search(p, search, rng, lo, LocalSearchMoves::Both);
    const auto done = r.metrics.find("starts_done");
    const std::string stall = lo.stall > 0 ? fmt::format(", a trial ending after {} kicks without a better route", lo.stall) : "";
    rule = fmt::format("ls: {} of up to {} trials of iterated local search (at most {} kicks per node{}) and a lower bound "
                       "(n = {})",
                       done == r.metrics.end() ? 0 : static_cast<int>(done->second), o_.trials, o_.kicks_per_node, stall, n);
    const double used = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    Budget bound = b;
    bound.max_time_s = std::max(0.05 * b.max_time_s, b.max_time_s - used);
    bound.max_evaluations = 0;
    if (o_.proof_evaluations_per_node > 0 && n <= o_.proof_max_n && p.symmetric) {
      bound.max_evaluations = static_cast<std::uint64_t>(o_.proof_evaluations_per_node) * static_cast<std::uint64_t>(n);
      BranchAndBoundOptions bo;
      bo.default_time_s = bound.max_time_s;
      const SolverResult proof = BranchAndBoundSolver(bo).solve_from(p, bound, rng, r.order);
      if (proof.cost < r.cost) r.order = proof.order, r.cost = proof.cost;
      r.lower_bound = std::min(r.cost, proof.lower_bound);
      r.metrics["proof_nodes"] = proof.metrics.count("nodes") ? proof.metrics.at("nodes") : 0;
      r.metrics["proof_evaluations"] = static_cast<double>(proof.evaluations);
      r.evaluations += proof.evaluations;
      rule += proof.proven_optimal ? " (then bnb from its route: proven)" : " (then bnb from its route: " + proof.message + ")";
    } else {
      std::string how;
      r.lower_bound = lower_bound(p, bound, rng, &how, &r.order);
      rule += " (" + how + ")";
    }
    r.proven_optimal = r.cost <= r.lower_bound + 1e-9 * std::max(1.0, std::abs(r.cost));
    r.metrics["gap_to_bound"] = gap(r.cost, r.lower_bound);
  }
  r.message = "auto: " + rule + (r.message.empty() ? "" : "; " + r.message);
  r.runtime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace pickopt::solvers
