// lower_bound (bounds.hpp), and the pruning and certification rules of computed bounds
// (detail/bounds_detail.hpp).
#include "pickopt/solvers/bounds.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "node_matrix.hpp"
#include "pickopt/solvers/detail/bounds_detail.hpp"

namespace pickopt::solvers {
namespace {

using node_matrix::kInf;

/// Relative slack for rounding (chosen: far above the double rounding of sums over thousands of edges, about
/// n 1e-16 relative, and far below any cost difference that matters).
constexpr double kRoundingTol = 1e-9;

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// Pruning and certification

double prune_threshold(double upper, bool integral) {
  const double tol = kRoundingTol * std::max(1.0, std::abs(upper));
  // integral: a cheaper tour costs at most upper - 1, so only a bound above that prunes; 100 tol keeps a bound
  // of upper - 1 that rounding lifted from pruning (chosen: 100 times the slack of a single bound)
  return integral ? upper - 1 + 100 * tol : upper - tol;
}

double certified(double bound, bool integral) {
  if (!std::isfinite(bound)) return bound;
  const double b = bound - kRoundingTol * std::max(1.0, std::abs(bound));
  return std::max(0.0, integral ? std::ceil(b) : b);  // costs are never negative (make_problem), nor is a bound
}

// ---------------------------------------------------------------------------------------------------------
// lower_bound

namespace {

/// The ascent of a bound: one long ascent from pi = 0 (bnb's root_settings in bnb.cpp are the same idea with
/// a larger budget, since a proof lives on its root bound).
AscentSettings bound_settings(int n) {
  AscentSettings s;
  // 30 n iterations within [200, 4000] (chosen, not tuned); the cap keeps n = 1000 near a second
  s.max_iterations = std::max(200, std::min(30 * n, 4000));
  // halve after n / 10 non-improving iterations, within [10, max_iterations / 20] (measured against n / 2 on
  // st70..pr1002: the same bounds to 0.05 % of the optimum except lin318 (0.34 -> 0.48 %), 1.4-2.5x faster)
  s.patience = std::max(10, std::min(n / 10, s.max_iterations / 20));
  s.lambda0 = 2.0;     // as Held, Wolfe & Crowder 1974 and Fisher 1981
  // 8 halvings of 2 (measured against 1e-5 on kroA200..pr1002 and generated ATSP 171-400: bounds at most 0.014 %
  // of the optimum lower, 15-35 % less time)
  s.min_lambda = 1e-2;
  return s;
}

/// Iterated-local-search kicks for the incumbent whose cost the step rule uses: n kicks up to this size, none
/// beyond (chosen, not tuned: a closer incumbent gives better steps where it is cheap; on large problems the
/// time goes to the ascent).
constexpr std::size_t kIncumbentKicksMaxN = 200;

}  // namespace

double lower_bound(const SequencingProblem& p, const Budget& budget, Rng& rng, std::string* method,
                   const std::vector<int>* incumbent) {
  if (p.n <= 3) {  // at most 3! = 6 routes: enumerate them
    if (method) *method = "exact (enumeration)";
    return route_cost(p, enumerate_best_route(p));
  }
  const ClosedTourForm f = closed_tour_form(p);
  Budget b = budget;
  b.target_cost = -kInf;  // a target cost means nothing to a bound
  if (b.max_time_s <= 0) b.max_time_s = kDefaultBoundTime_s;
  Progress progress(b);
  const bool given = incumbent && route_violation(p, *incumbent).empty();
  std::vector<int> tour = tour_from_route(f, given ? *incumbent : greedy_route(p));
  const double upper = given ? tour_cost(f, tour)
                             : improve_tour(f, tour, rng, p.n <= kIncumbentKicksMaxN ? static_cast<int>(p.n) : 0, &progress);
  if (f.symmetric) {
    const double lb = held_karp_ascent(f, initial_states(f), tour, upper, kInf, bound_settings(f.n), &progress).bound;
    if (method) *method = "held-karp 1-tree (Lagrangian ascent)";
    return std::min(certified(lb, p.integral), upper);
  }
  // Asymmetric: the assignment bound and the 1-tree bound of the symmetric transform (measured: the
  // transform's bound is the stronger on random and on nearly symmetric costs alike; the assignment is cheap).
  const EdgeStates st = initial_states(f);
  const Assignment ap = solve_assignment(f, st);
  double best = ap.value;
  std::string how = "assignment";
  const SymmetricTransform tr = symmetric_transform(f, st);
  std::vector<int> tour2;  // the incumbent in the transform: in(v), out(v), in(next), ...
  for (int v : tour) tour2.push_back(v), tour2.push_back(f.n + v);
  const double transformed =
      held_karp_ascent(tr.form, tr.states, tour2, upper, kInf, bound_settings(tr.form.n), &progress).bound;
  if (transformed > best) best = transformed, how = "held-karp 1-tree of the symmetric 2n-node transform";
  if (method) *method = how;
  return std::min(certified(best, p.integral), upper);
}

}  // namespace pickopt::solvers
