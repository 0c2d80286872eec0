#pragma once
// Internal operators of the `aco-pso` solver (aco_pso.cpp), exposed for the unit tests of
// tests/solvers/test_aco_pso_ma.cpp: the two parts of Ma et al. 2023 section 4.1 the paper names without a
// formula for a permutation, in the discrete reading chosen here (see aco_pso.cpp's header comment).
#include <cstddef>
#include <vector>

#include "pickopt/core/rng.hpp"

namespace pickopt::solvers::aco_pso_ops {

// ---- cross-mutation of the PSO particles with the smaller fitness values (Ma 4.1) --------------------------

/// Order crossover OX (Davis 1985) of two permutations of the same values: the child holds donor[lo..hi]
/// (inclusive, lo <= hi < size) at the same positions; the other slots, filled cyclically from hi + 1, take
/// the receiver's remaining values in the receiver's cyclic order from hi + 1. So the child is a permutation,
/// keeps the donor's segment in place and the receiver's relative order of everything else; equal parents
/// give that same permutation.
std::vector<int> order_crossover(const std::vector<int>& donor, const std::vector<int>& receiver, std::size_t lo,
                                 std::size_t hi);
/// OX with the cut [lo, hi] drawn uniformly from rng (two below() draws; lo <= hi). Size 0 or 1: the receiver.
std::vector<int> order_crossover(const std::vector<int>& donor, const std::vector<int>& receiver, Rng& rng);

/// Inversion mutation (Holland's inversion as a TSP mutation, reviewed by Larranaga et al. 1999): reverse
/// seq[lo..hi] for lo < hi drawn uniformly (two below() draws). A sequence of >= 2 distinct values always
/// changes (seq[lo] and seq[hi] trade places); shorter ones are left alone and draw nothing.
void inversion_mutation(std::vector<int>& seq, Rng& rng);

// ---- hybrid ant position update X(t+1) = X(t) + dX, dX = eta dT + eta' d(eta) (Ma 4.1 (1)) --------------

/// The scores of the directed edges i -> j whose summed change over a route is the ant's position change dX,
/// Ma 4.1 (1), written into `out` (n x n row-major, resized like the inputs):
///   s(i, j) = eta * pheromone_scale * pheromone_change(i, j) + eta_prime * heuristic(i, j)
/// eta: Ma's pheromone importance factor, eta_prime: the heuristic information importance factor. aco_pso.cpp
/// passes dT of the last pheromone update with scale 1 / max dT, and the heuristic d_nn / d.
void edge_scores(const std::vector<double>& pheromone_change, double pheromone_scale, const std::vector<double>& heuristic,
                 double eta, double eta_prime, std::vector<double>& out);

/// The ant's route as a position, and the moves that change it: one pass over the nodes in route order,
/// each node relocated (removed and re-inserted next to one of its candidate nodes, before or after it) to the
/// slot with the largest positive change of the route's summed edge score dX = sum s(added) - sum s(removed);
/// no move when no slot has dX > 0. At most `max_moves` relocations (0 = no limit beyond the one pass).
/// Fixed ends stay: an open path's fixed first node keeps position 0, a fixed last node position n - 1
/// (-1 = none); a closed tour's return edge is an edge like the others. Direction is kept, so the update is
/// exact on asymmetric scores. Reusable across calls (the linked-list workspace is kept).
class GuidedRelocation {
 public:
  GuidedRelocation(std::size_t n, bool closed, int first_fixed, int last_fixed);
  /// Apply the pass to `route` (a permutation of 0..n-1 honouring the fixed ends); returns the moves applied.
  /// `scores`: n x n edge scores (edge_scores()); `candidates[u]`: the nodes u may be put next to.
  int apply(std::vector<int>& route, const std::vector<double>& scores, const std::vector<std::vector<int>>& candidates,
            int max_moves);

 private:
  double s(const std::vector<double>& scores, int i, int j) const;
  bool slot_allowed(int x, int y, int u) const;
  std::size_t n_;
  bool closed_;
  int first_fixed_, last_fixed_;
  int sentinel_;  ///< the virtual node n closing an open path into a ring (its edges score 0)
  std::vector<int> succ_, pred_, order_;
};

}  // namespace pickopt::solvers::aco_pso_ops
