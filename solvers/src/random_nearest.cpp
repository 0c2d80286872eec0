// `random` (random traversal baseline) and `nearest` (nearest neighbour). Each counts one evaluation per
// complete route it builds.
#include <algorithm>

#include "pickopt/solvers/heuristics.hpp"

namespace pickopt::solvers {

const OptionTable<RandomOptions>& RandomOptions::table() {
  static const OptionTable<RandomOptions> t = [] {
    OptionTable<RandomOptions> tab;
    tab.integer("samples", &RandomOptions::samples, 1, 100000000,
                "random routes drawn, best kept (1 = the single random traversal of Zhang et al. 2024 Fig. 19)");
    return tab;
  }();
  return t;
}

namespace {

/// The cheapest of the routes make(0), make(1), ... make(count - 1), one evaluation each; the first route is always
/// built, the others only while the budget lasts.
template <class MakeRoute>
SolverResult best_of_routes(const SequencingProblem& p, const Budget& budget, std::size_t count, MakeRoute make) {
  Progress progress(budget);
  std::vector<int> best;
  double best_cost = 0;
  for (std::size_t k = 0; k < count; ++k) {
    if (k > 0 && progress.should_stop()) break;
    std::vector<int> route = make(k);
    const double cost = route_cost(p, route);
    progress.count();
    if (best.empty() || cost < best_cost) {
      best = std::move(route);
      best_cost = cost;
      progress.improved(cost);
    }
  }
  normalise_route(p, best);
  return progress.finish(std::move(best), best_cost);
}

}  // namespace

SolverResult RandomSolver::solve(const SequencingProblem& p, const Budget& budget, Rng& rng) const {
  return best_of_routes(p, budget, static_cast<std::size_t>(o_.samples), [&](std::size_t) { return random_route(p, rng); });
}

const OptionTable<NearestOptions>& NearestOptions::table() {
  static const OptionTable<NearestOptions> t = [] {
    OptionTable<NearestOptions> tab;
    tab.integer("starts", &NearestOptions::starts, 0, 100000000,
                "start nodes tried when the start is free, evenly spread; 0 = automatic: every node up to n = 464, "
                "else floor(1e8 / n^2) (each start costs O(n^2))");
    return tab;
  }();
  return t;
}

std::size_t NearestOptions::auto_starts(std::size_t n) {
  constexpr double kWork = 1e8;  // O(n^2) per start: 1e8 steps is well under a second
  const double nd = static_cast<double>(n);
  if (nd * nd * nd <= kWork) return n;
  return std::max<std::size_t>(1, static_cast<std::size_t>(kWork / (nd * nd)));
}

SolverResult NearestSolver::solve(const SequencingProblem& p, const Budget& budget, Rng&) const {
  const std::vector<int> all = possible_first_nodes(p);
  std::vector<int> firsts;
  const std::size_t limit = o_.starts == 0 ? NearestOptions::auto_starts(p.n) : static_cast<std::size_t>(o_.starts);
  const std::size_t want = std::min(all.size(), limit);
  for (std::size_t k = 0; k < want; ++k) firsts.push_back(all[k * all.size() / want]);
  return best_of_routes(p, budget, firsts.size(), [&](std::size_t k) { return nearest_neighbour_route(p, firsts[k]); });
}

}  // namespace pickopt::solvers
