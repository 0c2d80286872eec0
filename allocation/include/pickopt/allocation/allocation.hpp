#pragma once
// Multiple arms picking one plane of fruit (issue 12; Zhang et al. 2024 section 4.1, Figs. 13-14, Tables 7-9).
//
// An AllocationProblem is a set of arms, each with a home on the plane and the set of fruits it reaches, and the
// fruits. Its regions (Zhang's P1..Pb) partition the fruits by the set of arms that reach them; fruits no arm reaches
// are reported, never allocated. Allocation methods are registered by name (core/registry.hpp, as the solvers):
//   zhang-greedy    Zhang 4.1: a region reached by one arm goes to it; the shared regions, in increasing order of how
//                   many arms reach them, each whole to the reaching arm with the least task volume so far
//   balanced-fruit  single fruits of shared regions (not whole regions), minimising the largest task volume (exact:
//                   max-flow with a capacity per arm, the least capacity that lets every reachable fruit through)
//   makespan        allocation and sequencing together, minimising the system time (the longest arm's optimal tour).
//                   sharing: region (default, Zhang's collision rule: each shared region whole to one arm; depth-first
//                   over the regions with tour bounds, exact tours at the leaves) or fruit (regions split fruit by
//                   fruit: a local-search incumbent, then branch and bound over the shared fruits with 1-tree and exact
//                   (bnb) per-arm tour bounds). Proven optimal within its limits; beyond them or on its time limit the
//                   best found, not proven, with lower_bound and gap. min_separation_m > 0 keeps only allocations whose
//                   optimal tours keep the arms that far apart (closest_approach below), checked by the exact searches.
// Each arm's tour is closed: from its home through its fruits and back (Zhang 5.4: the arm starts from its initial
// pose). Task volume = number of fruits (Zhang Tables 7-8). Costs: per-arm cost models (distance by default).
// zhang-greedy and makespan (sharing: region) follow the paper's collision rule; balanced-fruit and makespan
// (sharing: fruit) share regions fruit by fruit, the separation model then being closest_approach.
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/fruits.hpp"
#include "pickopt/core/options.hpp"
#include "pickopt/core/registry.hpp"
#include "pickopt/solvers/solver.hpp"

namespace pickopt::allocation {

/// Most arms a layout may have (a region is a bit set of arms).
inline constexpr std::size_t kMaxArms = 32;

struct Arm {
  std::string name;
  Eigen::Vector2d base = Eigen::Vector2d::Zero();  ///< on the plane (m)
  Eigen::Vector2d home = Eigen::Vector2d::Zero();  ///< where its tour starts and ends (m)
};

struct AllocationProblem {
  std::vector<Arm> arms;
  std::vector<Eigen::Vector2d> fruits;  ///< on the plane (m)
  std::vector<std::string> fruit_ids;
  std::vector<std::uint32_t> reach;     ///< per fruit: bit a set when arm a reaches it
  /// Per arm: the cost of its moves over nodes 0 = its home and 1 + f = fruit f (only the home and the fruits it
  /// reaches are read). It must obey the triangle inequality: the makespan bound relies on a tour never getting
  /// cheaper when a fruit is added. Empty: the straight-line distance on the plane for every arm.
  std::vector<std::shared_ptr<const CostModel>> costs;
  std::string cost_unit = "m";          ///< of the costs: "m" (distance) or "s" (motion time with dwell)
};

/// Arm a's cost from node i to node j (0 = home, 1 + f = fruit f).
double arm_cost(const AllocationProblem& p, std::size_t arm, std::size_t from, std::size_t to);

/// Zhang's idealised row (and the `allocate --arms` contract): arms k = 0..M-1 with bases and homes at (k S, 0) on
/// the fruits' plane, each reaching the closed disc of radius R around its base; or, with `bases` given, arms at those
/// points instead (the same disc model; e.g. three arms on a triangle). InputError at the given options for M outside
/// 1..kMaxArms, S <= 0 or bases closer than 1 mm (overlapping bases), R <= 0, and at the fruits' source for fruits
/// whose heights differ by more than 1 mm (not on one plane).
struct RowLayout {
  std::size_t arms = 2;
  double spacing_m = 1.0;
  double reach_radius_m = 0.8;
  std::vector<Eigen::Vector2d> bases;  ///< explicit bases (m); empty: the row of `arms` at `spacing_m`
  InputError::Where arms_where{"option", 0, "arms"}, spacing_where{"option", 0, "spacing"}, reach_where{"option", 0, "reach_radius"},
      bases_where{"option", 0, "bases"};
};
AllocationProblem row_problem(const RowLayout& layout, const std::vector<Fruit>& fruits, const std::string& fruits_source);

/// n fruits uniform (by area) in the union of the discs of radius_m around `bases` on the plane z = height_m (Zhang 5.3:
/// "randomly generated points in the picking plane area of the arms"), ids "1".."n", by rejection from the bounding
/// box with Rng(seed). InputError (option keys "fruits", "radius_m") for n = 0, no bases or radius_m <= 0;
/// InfeasibleError when 100000 + 10000 n draws do not give n fruits (discs far apart and small for their box).
std::vector<Fruit> generate_union_fruits(const std::vector<Eigen::Vector2d>& bases, double radius_m, double height_m, std::size_t n,
                                         std::uint64_t seed);

/// One region: the arms that reach its fruits (bit set) and the fruits (indices), in the order of regions():
/// first the single-arm regions by arm, then by how many arms reach them, then by the lowest arm set.
struct Region {
  std::uint32_t arms = 0;
  std::vector<std::size_t> fruits;
};
std::vector<Region> regions(const AllocationProblem& p);
/// The fruits no arm reaches.
std::vector<std::size_t> unreachable(const AllocationProblem& p);

/// One arm's work: its fruits in visiting order and its closed tour's length.
struct ArmPlan {
  std::vector<std::size_t> order;  ///< fruit indices in visiting order
  double cost = 0;                 ///< of the closed tour, in the problem's cost_unit
  double length_m = 0;             ///< the closed tour's straight-line length on the plane
  bool proven_optimal = false;     ///< the tour is a proven optimum for these fruits
};

struct AllocationResult {
  std::string method;
  std::vector<ArmPlan> arms;
  std::vector<std::size_t> unreachable;
  double makespan = 0;              ///< the costliest arm tour, in the problem's cost_unit
  bool proven_optimal = false;      ///< the makespan is a proven optimum over every allocation (method makespan)
  /// Method makespan: a proven lower bound on the least makespan over every allocation (= makespan when proven,
  /// else the least bound of the search's open nodes); 0 for the other methods.
  double lower_bound = 0;
  /// Method makespan: (makespan - lower_bound) / lower_bound (core/gap.hpp), 0 when proven; NaN for the other
  /// methods or without a bound above 0.
  double gap = std::numeric_limits<double>::quiet_NaN();
  std::string message;
};

/// How each arm's fruits are sequenced: a registered sequencing solver (closed tour from the home). Sets of at most
/// `exact_max_fruits` fruits are solved by held-karp with a proof whatever the solver.
struct Sequencer {
  std::string solver = "ls";
  Settings settings;
  solvers::Budget budget;
  std::uint64_t seed = 1;
  std::size_t exact_max_fruits = 12;
  InputError::Where where{"option", 0, "sequencer"};
};
/// The closed tour of `fruits` from arm a's home.
ArmPlan sequence_arm(const AllocationProblem& p, std::size_t arm, const std::vector<std::size_t>& fruits, const Sequencer& s);

/// An allocation method: assigns every reachable fruit to one arm that reaches it, and sequences each arm.
class AllocationMethod {
 public:
  virtual ~AllocationMethod() = default;
  virtual AllocationResult allocate(const AllocationProblem& p, const Sequencer& s) const = 0;
};

/// The separation model for arms that share a region fruit by fruit: every arm starts its tour at t = 0; its tool point
/// moves on straight lines on the plane between its stops (home, fruits, home), each move taking its cost (distance:
/// unit speed, m as s; time objective: the move's seconds, its dwell included), and stays at the home when done.
/// Returns the closest approach of two arms' tool points over all time (exact: on every interval where both move
/// linearly the squared distance is a quadratic), and which pair; +inf with fewer than two arms.
struct Separation {
  double min_m = std::numeric_limits<double>::infinity();
  std::size_t arm_a = 0, arm_b = 0;
  double at = 0;  ///< when (in the cost unit)
};
Separation closest_approach(const AllocationProblem& p, const std::vector<ArmPlan>& arms);

using AllocationRegistry = Registry<std::unique_ptr<AllocationMethod>>;
/// zhang-greedy, balanced-fruit, makespan.
const AllocationRegistry& allocation_methods();

/// The per-arm fruit sets of zhang-greedy and balanced-fruit (no sequencing), for tests and the makespan bound.
std::vector<std::vector<std::size_t>> zhang_greedy_sets(const AllocationProblem& p);
std::vector<std::vector<std::size_t>> balanced_fruit_sets(const AllocationProblem& p);

}  // namespace pickopt::allocation
