// improve_tour (detail/bounds_detail.hpp): the upper-bound search of lower_bound, bnb and the allocation's exact
// search, on a closed-tour form, run by the one local-search engine (local_search.hpp: Lin-Kernighan or Or-3opt,
// Or-opt, kicks). The form becomes a closed SequencingProblem whose required edges carry a bonus -M with
// M = 2 (sum of row maxima) + 1, more than any tour's cost (row maxima bound every out-edge): no improving move
// removes them, and the iterated search only accepts tours at most as costly as its best, which holds them.
#include <algorithm>
#include <limits>
#include <vector>

#include "pickopt/solvers/detail/bounds_detail.hpp"
#include "pickopt/solvers/local_search.hpp"

namespace pickopt::solvers {

double improve_tour(const ClosedTourForm& f, std::vector<int>& tour, Rng& rng, int kicks, Progress* progress, int stall) {
  if (f.n < 4) return tour_cost(f, tour);
  const auto n = static_cast<std::size_t>(f.n);
  SequencingProblem q;
  q.name = "closed-tour form";
  q.n = n;
  q.d = f.c;
  q.symmetric = f.symmetric;
  q.end = EndRule::Closed;
  double rows = 0;
  for (std::size_t i = 0; i < n; ++i) rows += *std::max_element(q.d.begin() + static_cast<std::ptrdiff_t>(i * n),
                                                                 q.d.begin() + static_cast<std::ptrdiff_t>((i + 1) * n));
  const double big = 2 * rows + 1;
  for (const auto& [a, b] : f.required) {
    q.d[static_cast<std::size_t>(a) * n + static_cast<std::size_t>(b)] -= big;
    if (f.symmetric) q.d[static_cast<std::size_t>(b) * n + static_cast<std::size_t>(a)] -= big;
  }
  for (std::size_t i = 0; i < n; ++i) q.d[i * n + i] = 0;  // the form's diagonal is unused; keep it finite
  LocalSearchConfig cfg;  // the engine's defaults: both move families, 10 neighbours
  cfg.kicks = kicks;
  cfg.stall = stall;
  cfg.lk_depth = 5;
  cfg.segment_swap = true;
  // a nested budget: what is left of the caller's, without its target (the form's costs carry the bonus)
  Progress nested(progress ? progress->remaining() : Budget{});
  const std::vector<int> before = tour;
  local_search(q, tour, cfg, nested, rng);
  if (progress) progress->count(nested.evaluations());
  if (!has_required(f, tour) || tour_cost(f, tour) > tour_cost(f, before)) tour = before;  // not expected: see above
  return tour_cost(f, tour);
}

}  // namespace pickopt::solvers
