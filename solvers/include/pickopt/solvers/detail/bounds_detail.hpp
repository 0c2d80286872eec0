#pragma once
// The building blocks of the certified lower bounds (bounds.hpp) that the exact solver `bnb`, the makespan
// allocation and the tests share; not part of the stable interface (callers outside solvers/ that need only
// a bound use bounds.hpp). What they are:
//  - the closed-tour form of a problem: an open path or fixed ends become a closed tour with a dummy node
//    and required edges (the user never sees it; routes are mapped back);
//  - the Held–Karp 1-tree Lagrangian bound (Held & Karp 1970/1971) with subgradient ascent on node
//    penalties (step rule of Held, Wolfe & Crowder 1974; the direction mixes in the previous subgradient, as
//    in Volgenant & Jonker 1982, with Helsgaun's 2000 weights 0.7 / 0.3), constrained by included / excluded
//    edges for branch and bound, with reduced-cost edge elimination and fixing, and a candidate-graph
//    variant for large n;
//  - for asymmetric costs the assignment bound (Hungarian algorithm, shortest augmenting paths) and the
//    symmetric 2n-node transform (Jonker & Volgenant 1983), which the 1-tree machinery then bounds;
//  - an iterated local search (2-opt for symmetric costs, Or-opt, segment-swap kicks) for upper bounds.
// Each section below names the source file that implements it.
#include <utility>
#include <vector>

#include "pickopt/core/rng.hpp"
#include "pickopt/core/sequencing.hpp"
#include "pickopt/solvers/solver.hpp"

namespace pickopt::solvers {

// ---------------------------------------------------------------------------------------------------------
// closed_tour_form.cpp: the closed-tour form, and routes for tiny problems and first incumbents

/// A problem as a closed tour over `n` nodes. A closed problem is itself; an open one gets a dummy node
/// (index problem.n) with zero cost to and from every node, and the fixed start / end become required
/// edges dummy–start / end–dummy (arcs dummy->start, end->dummy when asymmetric). Every closed tour of the
/// form that contains the required edges maps to a route of the problem with the same cost, and back.
struct ClosedTourForm {
  int n = 0;
  std::vector<double> c;  ///< n * n, c[i * n + j]
  bool symmetric = true;
  bool integral = false;
  int dummy = -1;                              ///< the dummy node, or -1 for a closed problem
  std::vector<std::pair<int, int>> required;   ///< edges (symmetric) or arcs (asymmetric) every tour contains
  double at(int i, int j) const { return c[static_cast<std::size_t>(i) * static_cast<std::size_t>(n) + static_cast<std::size_t>(j)]; }
};

ClosedTourForm closed_tour_form(const SequencingProblem& problem);
/// A cyclic tour of the form -> a route of the problem (rotated, and reversed when symmetric, to honour start/end).
std::vector<int> route_from_tour(const ClosedTourForm& form, const SequencingProblem& problem, const std::vector<int>& tour);
/// A route of the problem -> a cyclic tour of the form.
std::vector<int> tour_from_route(const ClosedTourForm& form, const std::vector<int>& route);
/// Cost of a cyclic tour of the form.
double tour_cost(const ClosedTourForm& form, const std::vector<int>& tour);
/// True when the cyclic tour contains every required edge / arc of the form.
bool has_required(const ClosedTourForm& form, const std::vector<int>& tour);

/// Optimal route by enumerating every permutation (tiny problems, n <= 8).
std::vector<int> enumerate_best_route(const SequencingProblem& problem);
/// Nearest-neighbour route honouring the start and end rules.
std::vector<int> greedy_route(const SequencingProblem& problem);

// ---------------------------------------------------------------------------------------------------------
// edge_states.cpp: edge states and their propagation

/// Branch-and-bound constraints on edges (symmetric: both triangles kept equal) or arcs: n * n states.
using EdgeStates = std::vector<char>;
inline constexpr char kFree = 0;
inline constexpr char kIncluded = 1;
inline constexpr char kExcluded = 2;

/// Free everywhere except the diagonal (excluded) and the form's required edges (included), propagated.
EdgeStates initial_states(const ClosedTourForm& form);
/// Degree and subtour rules for included/excluded edges of a symmetric tour: a node with two included edges
/// loses its other edges, a node with only two usable edges keeps both, a path of included edges cannot be
/// closed early (and must be closed when it spans every node). False when no tour satisfies the states.
bool propagate_symmetric(int n, EdgeStates& states);
/// The same rules for arcs of an asymmetric tour (one arc out of and one into every node).
bool propagate_asymmetric(int n, EdgeStates& states);

// ---------------------------------------------------------------------------------------------------------
// one_tree.cpp: 1-trees, the Lagrangian ascent (Held & Karp 1970, 1971), elimination and fixing

/// A minimum 1-tree under penalised costs w(i,j) = c(i,j) + pi_i + pi_j: a spanning tree on every node but
/// `special`, plus the two cheapest usable edges at `special` (the dummy of an open path, else node 0).
struct OneTree {
  double value = 0;          ///< Lagrangian value: sum of w over the n edges - 2 sum pi (a lower bound)
  std::vector<int> degree;   ///< degree of each node in the 1-tree
  std::vector<int> parent;   ///< tree parent of each non-special node (-1 for the tree root and `special`)
  int special = 0;
  int s1 = -1, s2 = -1;      ///< the two neighbours of `special`
};
/// False when no 1-tree satisfies the states.
bool min_one_tree(const ClosedTourForm& form, const EdgeStates& states, const std::vector<double>& pi, OneTree& tree);
/// The 1-tree as a cyclic tour when every degree is 2, else empty.
std::vector<int> one_tree_tour(const OneTree& tree);

/// Limits of one ascent. lower_bound and bnb set every field by problem size (bound_settings in lower_bound.cpp,
/// root_settings / node_settings in bnb.cpp), as does the makespan allocation; the defaults serve the tests.
struct AscentSettings {
  int max_iterations = 1000;  ///< chosen, not tuned: a round number for the test-sized problems that use it
  int patience = 20;          ///< non-improving iterations before the step factor is halved (chosen, not tuned)
  double lambda0 = 2.0;       ///< initial step factor: 2, where Held, Wolfe & Crowder 1974 and Fisher 1981 start
  double min_lambda = 1e-4;   ///< stop below this step factor (chosen: 15 halvings of lambda0 = 2)
};

enum class AscentStatus {
  Open,        ///< bound below the pruning threshold: the node must be branched
  Pruned,      ///< bound reached the pruning threshold
  Tour,        ///< the 1-tree became a tour: it is optimal under the node's constraints
  Infeasible,  ///< no tour satisfies the constraints
  Stopped,     ///< the budget ran out during the ascent (bound is still valid)
};

struct AscentResult {
  AscentStatus status = AscentStatus::Open;
  double bound = 0;          ///< best Lagrangian value (valid lower bound); +inf when infeasible
  std::vector<double> pi;    ///< penalties giving `bound`
  OneTree tree;              ///< the 1-tree at `pi`
  std::vector<int> tour;     ///< when status == Tour
  int iterations = 0;
};

/// Subgradient ascent max_pi L(pi) from `pi0`, step t = lambda (upper - L) / |g|^2 on g = degree - 2.
/// Stops early once the bound reaches `prune_at` or the 1-tree is a tour. `progress` (optional) counts one
/// evaluation per 1-tree and is checked for the budget.
AscentResult lagrangian_ascent(const ClosedTourForm& form, const EdgeStates& states, std::vector<double> pi0,
                               double upper, double prune_at, const AscentSettings& settings, Progress* progress);

/// The ascent for large problems: up to 100 nodes it is lagrangian_ascent on `states`; beyond, it ascends on
/// a candidate graph (each node's 10 cheapest usable edges, the included ones and the edges of `tour`) and
/// evaluates L(pi) on the complete graph after each round (any pi gives a valid bound), adding that 1-tree's
/// edges to the candidates; the result's bound, penalties and tree are those of the complete graph.
AscentResult held_karp_ascent(const ClosedTourForm& form, const EdgeStates& states, const std::vector<int>& tour,
                              double upper, double prune_at, const AscentSettings& settings, Progress* progress);

/// Reduced-cost elimination and fixing at the penalties of `result`: exclude every free edge whose inclusion
/// would lift the 1-tree bound to `prune_at` or beyond, then include every free 1-tree edge whose removal
/// would. Returns the number of edges fixed either way (call propagate_symmetric afterwards).
int eliminate_edges(const ClosedTourForm& form, EdgeStates& states, const AscentResult& result, double prune_at);

// ---------------------------------------------------------------------------------------------------------
// assignment.cpp: the assignment bound (Hungarian algorithm by shortest augmenting paths)

/// Optimal assignment (each node one successor, one predecessor) under the states (excluded arcs unusable;
/// included arcs forced when propagated). Duals u, v with c_ij - u_i - v_j >= 0 on usable arcs.
struct Assignment {
  bool feasible = false;
  double value = 0;
  std::vector<int> succ;
  std::vector<double> u, v;
};
Assignment solve_assignment(const ClosedTourForm& form, const EdgeStates& states);
/// Re-solve `parent` after arcs were excluded: rows whose arc is now excluded are re-augmented from the parent's
/// duals (they stay feasible, since excluding arcs only removes dual constraints).
Assignment reassign(const ClosedTourForm& form, const EdgeStates& states, const Assignment& parent);
/// Cycles of a successor permutation.
std::vector<std::vector<int>> cycles_of(const std::vector<int>& succ);
/// Karp's (1979) patching: the assignment's subtours merged into one tour of the form, each time by the cheapest
/// exchange of two arcs between the largest cycle and another within `states`; empty when no exchange is allowed.
std::vector<int> patch(const ClosedTourForm& form, const EdgeStates& states, std::vector<int> succ);

// ---------------------------------------------------------------------------------------------------------
// transform.cpp: the symmetric 2n-node transform of an asymmetric form

/// The symmetric form of an asymmetric one (Jonker & Volgenant 1983): node i becomes i ("in") and n + i
/// ("out") joined by a required zero-cost edge; edge {n + i, j} costs c(i, j); in–in and out–out edges are
/// excluded, as are the edges of excluded arcs. Tours of the two correspond one to one with equal costs, so
/// the 1-tree machinery bounds asymmetric problems too (strong when costs are nearly symmetric).
struct SymmetricTransform {
  ClosedTourForm form;
  EdgeStates states;
};
SymmetricTransform symmetric_transform(const ClosedTourForm& asymmetric, const EdgeStates& arc_states);
/// A tour of the transform -> the tour of the asymmetric form (`n` nodes) it stands for.
std::vector<int> tour_from_transform(int n, const std::vector<int>& tour);

// ---------------------------------------------------------------------------------------------------------
// lower_bound.cpp: pruning and certification of computed bounds

/// Pruning threshold for an incumbent of cost `upper`: a node whose bound reaches it holds no cheaper tour
/// (integral costs: no tour cheaper by at least 1; real costs: by more than 1e-9 relative).
double prune_threshold(double upper, bool integral);
/// A computed bound made safe against rounding, rounded up for integral costs, and at least 0 (costs are >= 0).
double certified(double bound, bool integral);

// ---------------------------------------------------------------------------------------------------------
// tour_search.cpp: an iterated local search for upper bounds

/// Iterated local search on a cyclic tour of the form by the one local-search engine (local_search.hpp:
/// Lin-Kernighan when symmetric, Or-3opt when not, Or-opt; `kicks` double-bridge kicks), keeping the required
/// edges; counts its moves on `progress` and stops within what is left of its budget, or after `stall` kicks in a
/// row without a better tour (0 = never). Improves `tour` in place, returns its cost.
double improve_tour(const ClosedTourForm& form, std::vector<int>& tour, Rng& rng, int kicks, Progress* progress,
                    int stall = 0);

}  // namespace pickopt::solvers
