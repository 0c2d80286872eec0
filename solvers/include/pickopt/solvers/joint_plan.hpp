#pragma once
// Joint-space picking plans (Ma et al. 2023 sections 4.2-5; issue 10): a plan is an order of the reachable
// fruits' cycles (core/picking.hpp) and, for every waypoint, one IK branch. The cost of a plan is the sum of its
// segment costs (weighted joint travel, motion time, ...):
//   previous exit -> pre-pick (approach) -> pick (pick segment) -> drop-off (drop-off segment),
// where the exit of a cycle is its drop-off waypoint, or its pick waypoint when the scene has no drop-off
// (continuous picking, Zhang et al. 2024's end-picker). Between cycles the arm is in one "state": an exit
// waypoint in one branch (or the initial configuration before the first fruit). Every cycle's cost from each
// state to each of its exit states, minimised over its pre-pick and pick branches, is computed once.
//
// Methods: branch_dp (the exact branches for a given order), multi_weight (Ma's greedy, 4.2 / Fig. 10), exact_plan
// (order and branches together by dynamic programming over fruit subsets x states: a proven optimum), and
// JointPlanCost, which lets every sequencing solver work on the plan (pairwise relaxation + branch_dp re-scoring).
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "pickopt/core/picking.hpp"
#include "pickopt/core/sequencing.hpp"
#include "pickopt/solvers/solver.hpp"

namespace pickopt::solvers {

/// The three segments of a cycle (Ma eq. 3, "big in big": approach and drop-off fast, the pick segment slow).
enum class Segment { Approach, Pick, DropOff };

/// Cost of one segment between two configurations (>= 0, finite).
using SegmentCost = std::function<double(const JointVector& from, const JointVector& to, Segment kind)>;

/// Makes an independent SegmentCost (one per thread).
using SegmentCostFactory = std::function<SegmentCost()>;

/// Ma et al. 2023 4.2.1: f = sum_i w_i |theta_i - theta'_i|, the rated-power weighted joint travel (radians here).
SegmentCost weighted_joint_cost(const Eigen::VectorXd& weights);

class JointPlanProblem {
 public:
  /// InputError when the cost returns a negative or non-finite value, or weights/sizes disagree.
  JointPlanProblem(const PickCycles& cycles, const JointVector& initial, SegmentCost cost);
  /// The same tables built on `threads` threads (<= 1: this thread), each with its own cost from `make_cost` (for a
  /// cost that is not thread-safe, e.g. one holding a dynamics model); identical to the one-thread tables.
  JointPlanProblem(const PickCycles& cycles, const JointVector& initial, const SegmentCostFactory& make_cost, int threads);

  std::size_t size() const { return cycles_.size(); }
  const PickCycles& cycles() const { return pick_; }
  /// Number of states; state 0 is the initial configuration.
  std::size_t states() const { return state_q_.size(); }
  const JointVector& state_config(std::size_t s) const { return state_q_[s]; }
  /// The exit states of cycle j (its drop-off's branches, or its pick branches).
  const std::vector<std::size_t>& exit_states(std::size_t j) const { return cycles_[j].exits; }
  /// Cost of cycle j entered in state `from` and left in its exit state `exit_index` (index into exit_states(j)),
  /// minimised over the pre-pick and pick branches; infinity when `from` is not a state the arm can be in.
  double cycle_cost(std::size_t j, std::size_t from, std::size_t exit_index) const {
    return cycles_[j].cost[from * cycles_[j].exits.size() + exit_index];
  }
  /// The branches that realise cycle_cost(j, from, exit_index): {pre-pick branch, pick branch}.
  std::pair<int, int> cycle_branches(std::size_t j, std::size_t from, std::size_t exit_index) const;
  /// Branch combinations a cycle's full evaluation covers: |pre-pick| x |pick| x |exit| (Ma's 8 x 8 x 8).
  std::size_t combinations(std::size_t j) const;
  /// The segment cost used.
  const SegmentCost& segment_cost() const { return cost_; }

 private:
  struct Cycle {
    std::vector<std::size_t> exits;  ///< exit states
    std::vector<double> cost;        ///< states() x exits.size()
    std::vector<int> pre, pick;      ///< argmin branches, same layout
  };
  PickCycles pick_;
  SegmentCost cost_;
  std::vector<JointVector> state_q_;
  std::vector<Cycle> cycles_;
  void build_cycle(std::size_t j, const SegmentCost& cost);
};

/// One visit of a plan: the cycle, its branches, its exit state and its cost.
struct PlanVisit {
  std::size_t cycle = 0;
  int pre_branch = -1, pick_branch = -1;
  std::size_t exit_state = 0;
  double cost = 0;
};

/// One round of Ma's multiple-weighting method (Tables 4-6): the fruit chosen and its smallest weighted value.
struct WeightRound {
  std::size_t round = 0;     ///< 1-based
  std::size_t cycle = 0;     ///< the chosen cycle
  double weight = 0;         ///< its smallest value over all branch combinations
  std::size_t combinations = 0;  ///< branch combinations evaluated for the chosen fruit
};

struct JointPlan {
  std::vector<PlanVisit> visits;  ///< in picking order
  double cost = std::numeric_limits<double>::infinity();
  bool proven_optimal = false;    ///< for this plan's segment cost, over all orders and branches
  double lower_bound = -std::numeric_limits<double>::infinity();
  std::vector<WeightRound> rounds;  ///< multi_weight only
  std::uint64_t evaluations = 0;    ///< cycle-cost look-ups
  std::string message;
  std::vector<std::size_t> order() const;
};

/// The exact branches for `order` (cycle indices, each once): a shortest path over the states, O(n S E).
JointPlan branch_dp(const JointPlanProblem& p, const std::vector<std::size_t>& order);

/// Ma et al. 2023 4.2 (Fig. 10): from the initial configuration, evaluate every remaining fruit over all branch
/// combinations (pre-pick x pick x drop-off), take the fruit with the smallest weighted value (ties: the lowest
/// index), move to its drop-off branch, repeat.
JointPlan multi_weight(const JointPlanProblem& p);

struct ExactPlanOptions {
  std::size_t max_n = 16;          ///< refuse larger problems (InputError): 2^n x states values
  double max_memory_gib = 2.0;     ///< refuse a table larger than this (InputError)
};
/// Order and branches together: dynamic programming over (set of picked fruits, state), Held & Karp's recursion on
/// the state graph. A proven optimum unless the budget stops it (then the greedy plan with branch_dp, not proven).
JointPlan exact_plan(const JointPlanProblem& p, const Budget& budget, const ExactPlanOptions& options = {});

/// The plan as a sequencing problem for every solver: node 0 is the initial configuration (the fixed start), nodes
/// 1..n the cycles, free end. The pairwise cost i -> j is min over i's exit states and j's exit states of
/// cycle_cost(j, ., .): a relaxation (pairwise_relaxation() is true), so bounds proven on it bound the plan;
/// sequence_cost() is branch_dp's exact cost of the order.
class JointPlanCost final : public CostModel {
 public:
  explicit JointPlanCost(std::shared_ptr<const JointPlanProblem> problem);
  std::size_t size() const override { return n_ + 1; }
  double cost(std::size_t from, std::size_t to) const override { return d_[from * (n_ + 1) + to]; }
  std::string kind() const override { return "joint-plan"; }
  bool pairwise_exact() const override { return false; }
  bool pairwise_relaxation() const override { return true; }
  double sequence_cost(const std::vector<int>& order, bool closed) const override;
  const JointPlanProblem& plan() const { return *problem_; }

 private:
  std::shared_ptr<const JointPlanProblem> problem_;
  std::size_t n_;
  std::vector<double> d_;
};

/// The sequencing problem of JointPlanCost (labels "start", then the fruit ids).
SequencingProblem joint_plan_sequencing_problem(std::shared_ptr<const JointPlanProblem> problem, const std::vector<std::string>& fruit_ids);

/// A solver's route on joint_plan_sequencing_problem turned into a plan (node 0 dropped, branches by branch_dp).
JointPlan plan_from_route(const JointPlanProblem& p, const std::vector<int>& route);

}  // namespace pickopt::solvers
