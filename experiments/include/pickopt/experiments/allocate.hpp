#pragma once
// One multi-arm allocation run (issue 12), shared by `pickopt allocate` and the runner's `allocate` task: the problem
// from an idealised row or a layout file, the objective's per-arm costs, the method, and the result as JSON.
//
// Objectives (costs of an arm's closed tour from its home):
//   distance  straight-line distance on the picking plane (m)
//   time      synchronised joint motion time (energy/motion_time.hpp) plus the layout's dwell per fruit (s). Each
//             fruit is visited in one IK branch per arm: the pre-pick branch nearest the arm's home (least sum |dq|)
//             and the pick branch nearest that; a move between fruits i -> j is pick_i -> pre_i -> pre_j -> pick_j
//             (the approach at the joint speed limits). Per move c(i, j) = t(pre_i, pre_j) + a_i + a_j + (d_i + d_j) / 2
//             with a = t(pre, pick), d = dwell (0 at the home), so a closed tour costs its motion time plus every
//             dwell; c obeys the triangle inequality, which the makespan bound needs (synchronised trapezoid times
//             are subadditive: concave in each joint's distance, and a max over joints; for the S-curve it is checked
//             on built matrices in the tests, not proven).
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pickopt/allocation/allocation.hpp"
#include "pickopt/allocation/layout.hpp"
#include "pickopt/energy/motion_time.hpp"

namespace pickopt::experiments {

enum class AllocationObjective { Distance, Time };

struct AllocateRequest {
  std::optional<allocation::Layout> layout;  ///< when absent: the idealised row
  allocation::RowLayout row;
  std::vector<Fruit> fruits;
  std::string fruits_source;
  std::string method = "makespan";
  Settings method_settings;
  InputError::Where method_where{"option", 0, "method"};
  allocation::Sequencer sequencer;
  AllocationObjective objective = AllocationObjective::Distance;
  InputError::Where objective_where{"option", 0, "objective"};
  energy::MotionOptions motion;
};

struct AllocateOutcome {
  allocation::AllocationProblem problem;
  allocation::AllocationResult result;
  std::vector<allocation::Region> regions;
  std::string objective;                   ///< "distance" | "time"
  std::vector<double> arm_time_s;          ///< per arm: its tour's motion time + dwell (NaN without robots)
  std::vector<allocation::CircleFit> fits; ///< reach: circle only
  std::string reach;                       ///< "disc" (row), "ik", "circle"
  double reach_radius_m = 0;               ///< disc: its radius (for plots)
  allocation::Separation separation;       ///< the arms' closest approach working simultaneously (closest_approach)
  double runtime_s = 0;
};

/// Bases "x,y;x,y;..." (or separated by spaces) in metres (the task's bases_m, allocate --bases); InputError at `where`.
std::vector<Eigen::Vector2d> parse_bases(const std::string& text, const InputError::Where& where);

/// InputError at the request's wheres (unknown method, a time objective without robots, ...).
AllocateOutcome run_allocate(const AllocateRequest& request);

/// The per-arm time costs of a layout problem (objective `time`; see above), nodes 0 = home, 1 + f = fruit f; fruits an
/// arm does not reach get +inf (never read).
std::vector<std::shared_ptr<const CostModel>> allocation_time_costs(const allocation::LayoutProblem& lp, double dwell_s,
                                                                   const energy::MotionOptions& motion);

/// The `pickopt allocate --format json` document (the contract of issue 12 plus units, per-arm times, reach fit).
nlohmann::json allocate_json(const AllocateOutcome& o);

}  // namespace pickopt::experiments
