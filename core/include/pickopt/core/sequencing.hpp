#pragma once
// The picking-sequence problem (Zhang et al. 2024 eq. 26; Ma et al. 2023 section 4): visit n nodes once,
// from an optional fixed start, under an end rule, minimising the summed travel cost of a cost model.
// Costs may be asymmetric (with an energy model, lifting a laden arm costs more than lowering it).
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "pickopt/core/errors.hpp"

namespace pickopt {

/// Cost of travelling between visits. Implementations: Euclidean 2-D/3-D, explicit matrix, TSPLIB distances;
/// later joint-space models whose visits carry several IK branches. Solvers never call a CostModel in
/// their inner loops: the problem caches the pairwise matrix. A model whose true sequence cost depends on
/// more than consecutive pairs (branch choice across a whole sequence) says so with pairwise_exact() ==
/// false and overrides sequence_cost(); the pairwise cost is then the model's stated optimistic pair cost and
/// results are re-scored with sequence_cost() at the solver boundary, so solvers need no change.
class CostModel {
 public:
  virtual ~CostModel() = default;
  virtual std::size_t size() const = 0;
  virtual double cost(std::size_t from, std::size_t to) const = 0;
  virtual std::string kind() const = 0;  ///< e.g. "euclidean-2d", "tsplib:EUC_2D", "matrix"
  virtual bool pairwise_exact() const { return true; }
  /// True when the pairwise costs are a relaxation of the true cost: for every sequence, the sum of its pairwise
  /// costs never exceeds sequence_cost(). A bound proven on the pairwise problem then bounds the true optimum too;
  /// otherwise a re-scored result keeps no bound and no proof (solvers/src/solver.cpp).
  virtual bool pairwise_relaxation() const { return pairwise_exact(); }
  /// Cost of visiting `order` (node indices); `closed` adds the return to order.front().
  virtual double sequence_cost(const std::vector<int>& order, bool closed) const;
};

/// An explicit n x n matrix (row-major; cost(i, j) = m[i * n + j]).
class MatrixCost final : public CostModel {
 public:
  MatrixCost(std::size_t n, std::vector<double> row_major, std::string kind = "matrix");
  std::size_t size() const override { return n_; }
  double cost(std::size_t from, std::size_t to) const override { return m_[from * n_ + to]; }
  std::string kind() const override { return kind_; }

 private:
  std::size_t n_;
  std::vector<double> m_;
  std::string kind_;
};

enum class EndRule {
  Closed,  ///< return to the first visit (Zhang's closed tour)
  Free,    ///< end anywhere
  Fixed,   ///< end at SequencingProblem::end_node
};

/// A problem as solvers see it: n nodes, the dense cost matrix, start and end rules, labels for output.
struct SequencingProblem {
  std::string name;
  std::size_t n = 0;
  std::vector<double> d;             ///< n * n, d[i * n + j] = cost(i -> j)
  int start = -1;                    ///< node that must come first; -1 = any
  EndRule end = EndRule::Closed;
  int end_node = -1;                 ///< for EndRule::Fixed
  bool symmetric = true;             ///< d(i, j) == d(j, i) for all pairs (to 1e-12 relative)
  bool integral = false;             ///< all costs are integers (TSPLIB rounding): bounds may be rounded up
  std::vector<std::string> labels;   ///< output id of each node (TSPLIB 1-based ids, fruit ids)
  std::shared_ptr<const CostModel> model;

  double c(int i, int j) const { return d[static_cast<std::size_t>(i) * n + static_cast<std::size_t>(j)]; }
  const double* row(int i) const { return d.data() + static_cast<std::size_t>(i) * n; }
  bool closed() const { return end == EndRule::Closed; }
};

/// Where the start and end of a problem were given (a descriptor's file:line: key, or a command-line option),
/// so that make_problem's errors point there; core names no command-line flag itself.
struct EndpointSources {
  InputError::Where start{"input", 0, "start"};
  InputError::Where end{"input", 0, "end"};
};

/// Build a problem from a cost model: caches the matrix, detects symmetry and integrality, validates
/// start/end (InputError at `where.start` / `where.end` with the allowed range). Labels default to "1".."n".
/// Refuses (check_problem_size) a model too large for the dense matrix before allocating it.
SequencingProblem make_problem(std::shared_ptr<const CostModel> model, std::string name, int start = -1,
                               EndRule end = EndRule::Closed, int end_node = -1, std::vector<std::string> labels = {},
                               const EndpointSources& where = {});

/// Largest node count whose dense cost matrices (the problem's cache and a model's copy: 16 n^2 bytes) fit in
/// half of this machine's physical memory.
std::size_t max_problem_nodes();
/// InputError at `where` (value n, allowed "<= max_problem_nodes()") when n nodes cannot be held; call it
/// before allocating anything of size n (readers, generators).
void check_problem_size(std::size_t n, const InputError::Where& where);

/// Cost of a route (a permutation of all nodes) under the problem's end rule, from the cached matrix.
double route_cost(const SequencingProblem& p, const std::vector<int>& order);
/// Empty when `order` is a valid route (a permutation of 0..n-1 honouring start and end), else why not.
std::string route_violation(const SequencingProblem& p, const std::vector<int>& order);

}  // namespace pickopt
