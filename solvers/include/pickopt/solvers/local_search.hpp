#pragma once
// Route building blocks shared by the heuristic solvers, and the one local-search engine, used alone (solvers
// `2opt`, `oropt`, `ls`, and `auto` beyond bnb's range) and as the polish step of `sa` and `aco-pso`. Moves:
// 2-opt, Or-opt (segments of 1-3 nodes, both orientations), Lin-Kernighan (flip-based, symmetric costs; an open
// path runs as a closed tour through a dummy node) and Or-3opt (segment exchange without reversal, for
// asymmetric costs), with neighbour lists, don't-look bits and double-bridge kicks (iterated local search).
//
// Routes are permutations of all n nodes under the problem's end rule, handled natively: a closed tour
// (return edge included, rotation-invariant, so a fixed start only fixes how the result is printed), an open
// path with a free end, or an open path ending at a fixed node; an open path's fixed start stays at
// position 0 and a fixed end node at position n-1. Costs may be asymmetric: every move's cost change is
// computed exactly for d(i,j) != d(j,i) (a reversed segment's internal edges included).
#include <algorithm>
#include <string>
#include <vector>

#include "pickopt/core/rng.hpp"
#include "pickopt/core/sequencing.hpp"
#include "pickopt/solvers/solver.hpp"

namespace pickopt::solvers {

/// Which positions of a route a search may change: [lo, hi] (0-based, inclusive). Closed tours: all of
/// them (neighbours wrap around); open paths: position 0 is locked by a fixed start, n-1 by a fixed end.
struct RouteFrame {
  int n = 0;
  bool closed = true;
  int lo = 0;
  int hi = -1;
  int movable() const { return hi - lo + 1; }
};
RouteFrame route_frame(const SequencingProblem& p);

/// A uniformly random valid route (Fisher–Yates over the free nodes, draws from rng.below()).
std::vector<int> random_route(const SequencingProblem& p, Rng& rng);
/// Greedy nearest neighbour from `first` (must be the fixed start of an open path when there is one;
/// a fixed end node is visited last). O(n^2).
std::vector<int> nearest_neighbour_route(const SequencingProblem& p, int first);
/// Nodes a nearest-neighbour construction may begin from: the fixed start of an open path, else every node
/// except a fixed end (a closed tour is rotated afterwards, so any node will do).
std::vector<int> possible_first_nodes(const SequencingProblem& p);
/// Put a closed tour's fixed start at position 0 (rotation; the cost is unchanged). No-op otherwise.
void normalise_route(const SequencingProblem& p, std::vector<int>& order);

/// The one candidate-list builder: for each node i of n, its (at most) k other nodes j with the smallest key(i, j)
/// (ties by index) among those usable(i, j) admits, cheapest first. O(n^2 log k).
template <class Key, class Usable>
std::vector<std::vector<int>> nearest_candidates(int n, int k, Key key, Usable usable) {
  std::vector<std::vector<int>> out(static_cast<std::size_t>(std::max(0, n)));
  std::vector<int> others;
  for (int i = 0; i < n; ++i) {
    others.clear();
    for (int j = 0; j < n; ++j)
      if (j != i && usable(i, j)) others.push_back(j);
    const auto keep = static_cast<std::ptrdiff_t>(std::min<std::size_t>(others.size(), static_cast<std::size_t>(std::max(0, k))));
    std::partial_sort(others.begin(), others.begin() + keep, others.end(), [&](int a, int b) {
      const double ka = key(i, a), kb = key(i, b);
      return ka < kb || (ka == kb && a < b);
    });
    out[static_cast<std::size_t>(i)].assign(others.begin(), others.begin() + keep);
  }
  return out;
}

/// For each node, its k cheapest other nodes by d(i,j) + d(j,i) (the candidate moves of the local search).
std::vector<std::vector<int>> neighbour_lists(const SequencingProblem& p, int k);

enum class LocalSearchMoves {
  TwoOpt,  ///< segment reversal (2-opt; on asymmetric costs the reversed segment's own edges are re-costed)
  OrOpt,   ///< move a segment of 1..3 nodes elsewhere, in either orientation (Or 1976)
  Both,    ///< 2-opt and Or-opt until neither improves (`ls`)
};

struct LocalSearchConfig {
  LocalSearchMoves moves = LocalSearchMoves::Both;
  int neighbours = 10;  ///< candidate list length k
  int kicks = 0;        ///< iterated local search: double-bridge kicks after the first local optimum (0 = plain LS)
  int kick_segment = 100;  ///< longest segment a double-bridge kick exchanges (a "local" double bridge)
  int lk_depth = 1;  ///< symmetric closed tours: Lin-Kernighan moves of up to this many flips (1 = plain 2-opt)
  bool segment_swap = false;  ///< also Or-3opt: exchange two consecutive segments of any length, no reversal
  int stall = 0;  ///< end the kicks after this many consecutive kicks without a better route (0 = never)
};

/// Improve `order` (a valid route of `p`) in place to a local optimum of the chosen moves, using neighbour
/// lists and don't-look bits; with kicks > 0, iterated local search (Lourenço, Martin & Stützle 2003):
/// double-bridge perturbation, re-optimise, keep the better route. Counts each move evaluation on
/// `progress` and stops early when its budget is exhausted (the route is valid whenever it returns).
/// Returns the cost of the returned route (tracked from move deltas, equal to route_cost up to rounding).
double local_search(const SequencingProblem& p, std::vector<int>& order, const LocalSearchConfig& config,
                    Progress& progress, Rng& rng);

/// The `polish` option of `sa` and `aco-pso`: "none", "2opt", "oropt" or "ls".
inline const std::vector<std::string>& polish_choices() {
  static const std::vector<std::string> c{"none", "2opt", "oropt", "ls"};
  return c;
}
/// Apply the named polish to `order` (no-op for "none"); returns the route's cost.
double polish_route(const SequencingProblem& p, std::vector<int>& order, double cost, const std::string& polish,
                    Progress& progress, Rng& rng);

}  // namespace pickopt::solvers
