#pragma once
// Joint-space picking plans end to end (issue 10; `pickopt plan` and, later, the `plan` task): a scene
// (core/picking.hpp) -> IK cycles -> the plan problem under an objective -> a method -> the plan with its totals.
//
// Objectives (the segment cost the method minimises):
//   joint-weighted  Ma et al. 2023 4.2: sum_i w_i |delta theta_i|, w = rated power / reference power (Table 3)
//   time            synchronised joint motion time (energy/motion_time.hpp), the pick segment at V1 / k (Ma eq. 3)
//   distance        straight-line travel of the tool point between waypoints (m); the IK branches of a waypoint tie on
//                   it, and the tie is broken by the weighted joint travel (1e-9 m per weighted rad)
// Methods: multi-weight (Ma's greedy, 4.2), multi-weight+dp (its order with the exact branches), exact (order and
// branches by dynamic programming: proven optimal for the objective), or any sequencing solver (sa, ls, bnb, ...)
// on the plan's pairwise relaxation, re-scored with the exact branches (a proof survives only when the true cost
// meets the relaxation's bound).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pickopt/core/options.hpp"
#include "pickopt/core/picking.hpp"
#include "pickopt/energy/energy_fit.hpp"
#include "pickopt/energy/energy_model.hpp"
#include "pickopt/energy/joint_weights.hpp"
#include "pickopt/energy/motion_time.hpp"
#include "pickopt/energy/wear.hpp"
#include "pickopt/experiments/task.hpp"
#include "pickopt/solvers/joint_plan.hpp"
#include "pickopt/solvers/solver.hpp"

namespace pickopt::experiments {

/// The exact plan's options (max_n, max_memory_gib), declared once.
const OptionTable<solvers::ExactPlanOptions>& exact_plan_options_table();
/// Every plan method with its summary and options (for the `plan` task and `pickopt validate --keys`).
std::vector<MethodInfo> plan_method_infos();

/// The objective names, in order.
const std::vector<std::string>& plan_objectives();
/// The method names: the plan's own, then every registered sequencing solver that accepts asymmetric costs.
std::vector<std::string> plan_methods();

struct PlanRequest {
  std::string method = "multi-weight";
  std::string objective = "joint-weighted";
  Settings settings;                   ///< a sequencing solver's options (or the exact plan's max_n, max_memory_gib)
  std::uint64_t seed = 1;
  std::uint64_t stream = 0;
  solvers::Budget budget;
  energy::MotionOptions motion;        ///< approach and drop-off segments (Ma's V1)
  double speed_ratio_k = 10;           ///< Ma eq. 3: V1 = k V2 for the pick segment
  energy::WeightNormalisation weights = energy::WeightNormalisation::ReferencePower;
  energy::WearOptions wear;            ///< the inner rotor's factor (0: each joint's gear ratio; Ma Table 9 implies 1000)
  energy::EnergyOptions energy;        ///< the dynamics energy model's options (regeneration, quadrature), for totals and objectives
  int threads = 0;                     ///< threads for the cost tables (0: every core); the plan is the same on any count
  InputError::Where method_where{"command line", 0, "--solver"};
  InputError::Where objective_where{"command line", 0, "--objective"};
  InputError::Where k_where{"command line", 0, "--k"};
};

/// One segment of a visit as the dynamics model prices it (kinds: approach, pick, dwell, drop_off).
struct SegmentTotals {
  std::string kind;
  double time_s = 0;
  double energy_j = 0;
  double gear_damage = 0;  ///< summed over the joints (0 when unknown)
};

/// Totals of a plan, whatever it was optimised for.
struct PlanTotals {
  double distance_m = 0;                 ///< tool-point straight-line travel through every waypoint from the start
  double weighted_joint_cost_rad = 0;    ///< sum_i w_i |delta theta_i| with theta in radians
  double weighted_joint_cost_deg = 0;    ///< the same in degrees (Ma Tables 4-6's unit)
  double motion_time_s = 0;              ///< sum of synchronised segment times (pick segments at V1 / k)
  double dwell_s = 0;                    ///< scene dwell per fruit x fruits
  double task_time_s = 0;                ///< motion + dwell
  bool has_energy = false;               ///< the robot has what the dynamics energy model needs (inertials, ...)
  std::string energy_note;               ///< why not, when not
  double energy_wh = 0;                  ///< electrical energy of every move and dwell (energy/energy_model.hpp, dynamics)
  std::vector<double> fruit_energy_wh;   ///< per visit: approach + pick + dwell + drop-off
  std::vector<double> gear_damage;       ///< per joint: life used (energy/wear.hpp GearDamageModel); empty when unknown
  std::vector<double> fruit_gear_damage; ///< per visit, summed over the joints
  std::vector<std::vector<SegmentTotals>> fruit_segments;  ///< per visit its segments (when has_energy)
  // the quantities of `pickopt energy fit` (energy/energy_fit.hpp), when has_energy (rotation always)
  double mech_positive_j = 0;            ///< integral of sum max(tau_i qd_i, 0) over every move
  double current_sq_a2s = 0;             ///< integral of sum (tau_i / (K_i g_i))^2 over every move and dwell
  double rotation_rad = 0;               ///< sum over the joints of |delta theta| through every waypoint
  std::string gear_note;                 ///< why there is no gear damage, when there is none
};

struct PlanOutcome {
  PickCycles cycles;
  solvers::JointPlan plan;
  std::vector<JointVector> exit_configs;  ///< per visit: the drop-off branch (or the pick branch without drop-off)
  PlanTotals totals;
  std::string method, objective;
  energy::EnergyOptions energy_options;  ///< those the totals were computed with
  bool proven_optimal = false;           ///< for `objective`, over every order and branch
  double objective_value = 0;            ///< the plan's cost under the objective
  double lower_bound = -std::numeric_limits<double>::infinity();
  double runtime_s = 0;
  std::uint64_t evaluations = 0;
  std::string termination, message;
  std::vector<JointVector> path;              ///< the initial configuration, then every waypoint in order
  std::vector<energy::JointWear> wear;        ///< rotor wear of the plan (Ma eq. 7), per joint
  std::string wear_fingerprint;               ///< the robot's rotors, for the wear ledger
};

/// Check method, objective and options (InputError at the request's locations) before any IK.
void check_plan_request(const PickScene& scene, const PlanRequest& request);
/// Build the cycles and plan. InfeasibleError when no fruit is reachable (the unreachable ones are in the message).
PlanOutcome plan_picking(const PickScene& scene, const PlanRequest& request);
/// The JSON contract of `pickopt plan` (experiments/README or issue 10): order as 1-based fruit rows, waypoints in
/// radians (and degrees), totals, unreachable fruits, proof, rounds for multi-weight.
nlohmann::json plan_json(const PickScene& scene, const PlanOutcome& outcome);

/// The wear block of a plan JSON (`pickopt wear --add`): robot, fingerprint, task time and per joint its wear.
struct PlanWear {
  std::string source, robot, fingerprint;
  energy::LedgerTask task;
};
/// InputError naming the file and key when the file is not a plan JSON with a wear block.
PlanWear read_plan_wear(const std::string& path);

/// `pickopt energy fit --runs` with a plan column: each such run's mech_positive_j, copper_a2s and rotation_rad from
/// its plan's totals.fit_quantities (written by pickopt plan for a robot with inertials). InputError at the runs
/// file's line and column plan naming the plan and what is wrong with it.
void fill_runs_from_plans(std::vector<energy::MeasuredRun>& runs, const std::string& runs_source);

}  // namespace pickopt::experiments
