// The cost-model registry (cost_models.hpp).
#include "pickopt/experiments/cost_models.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "pickopt/core/ik.hpp"
#include "pickopt/core/text_io.hpp"

namespace pickopt::experiments {
namespace {

/// Tool-point travel between two configurations in `dims` dimensions (2: x, y only, as Zhang's distances).
/// Every IK branch of a waypoint puts the tool at the same point: the branches tie on distance, and the tie is
/// broken by the weighted joint travel (1e-9 m per weighted rad, below any distance that matters), as a
/// controller choosing the nearest IK solution would.
solvers::SegmentCost tool_travel(const JointCostContext& c, int dims) {
  const RobotModel* robot = c.robot;
  const Eigen::VectorXd w = c.weights;
  return [robot, w, dims](const JointVector& a, const JointVector& b, solvers::Segment) {
    Eigen::Vector3d d = fk(*robot, a).translation() - fk(*robot, b).translation();
    if (dims == 2) d.z() = 0;
    return d.norm() + 1e-9 * weighted_joint_distance(a, b, w);
  };
}

std::vector<CostModelInfo> make_models() {
  std::vector<CostModelInfo> m;
  m.push_back({"distance-2d", "straight-line distance in the horizontal plane (x, y): Zhang et al. 2024's distances ignore z", "m",
               [](std::vector<Eigen::Vector3d> p) { return std::make_shared<const EuclideanCost>(std::move(p), 2); },
               [](const JointCostContext& c) { return tool_travel(c, 2); }});
  m.push_back({"distance-3d", "straight-line distance in space (x, y, z) of the tool point", "m",
               [](std::vector<Eigen::Vector3d> p) { return std::make_shared<const EuclideanCost>(std::move(p), 3); },
               [](const JointCostContext& c) { return tool_travel(c, 3); }});
  // Ma et al. 2023 4.2.1: sum_i w_i |delta theta_i|, w = rated power / reference power (Table 3)
  m.push_back({"joint-weighted", "Ma et al. 2023's rated-power weighted joint travel sum_i w_i |delta theta_i| (needs a robot)", "weighted rad",
               nullptr, [](const JointCostContext& c) { return solvers::weighted_joint_cost(c.weights); }});
  // synchronised joint motion (energy/motion_time.hpp); the pick segment at V1 / k (Ma eq. 3)
  m.push_back({"time", "synchronised joint motion time, trapezoid or S-curve per joint, the pick segment at V1 / k (needs a robot)", "s",
               nullptr, [](const JointCostContext& c) -> solvers::SegmentCost {
                 const RobotModel* robot = c.robot;
                 const energy::MotionOptions approach = c.approach, pick = c.pick;
                 return [robot, approach, pick](const JointVector& a, const JointVector& b, solvers::Segment kind) {
                   return energy::segment_time(*robot, a, b, kind == solvers::Segment::Pick ? pick : approach).time_s;
                 };
               }});
  // electrical energy from rigid-body dynamics (energy/energy_model.hpp), the dwell held at the pick configuration
  m.push_back({"energy", "electrical energy from rigid-body dynamics (KDL) along each synchronised move, plus the dwell held at the pick (needs a robot with inertials)", "J",
               nullptr, [](const JointCostContext& c) -> solvers::SegmentCost {
                 // one model per plan: the model keeps scratch space (not thread-safe), a plan is built on one thread
                 std::shared_ptr<const energy::EnergyModel> model = energy::make_energy_model("dynamics", *c.robot, c.energy);
                 const energy::MotionOptions approach = c.approach, pick = c.pick;
                 const double dwell = c.dwell_s;
                 return [model, approach, pick, dwell](const JointVector& a, const JointVector& b, solvers::Segment kind) {
                   if (kind != solvers::Segment::Pick) return model->move(a, b, approach).energy_j;
                   return model->move(a, b, pick).energy_j + (dwell > 0 ? model->hold(b, dwell).energy_j : 0.0);
                 };
               }});
  // load-aware gear damage (energy/wear.hpp): the Harmonic Drive rating rule on the dynamics model's torques, summed
  // over the joints, in millionths of the rated life so that a move costs O(1) (solvers' tolerances are absolute)
  m.push_back({"wear", "gear damage summed over the joints: integral |n_in| |tau|^3 dt / (L_n n_N T_N^3) from rigid-body dynamics, in ppm of the rated life (needs inertials and rotor.rated_torque_nm)", "ppm rated life",
               nullptr, [](const JointCostContext& c) -> solvers::SegmentCost {
                 std::shared_ptr<const energy::EnergyModel> model = energy::make_energy_model("dynamics", *c.robot, c.energy);
                 const auto gear = std::make_shared<const energy::GearDamageModel>(*c.robot, c.wear);
                 const energy::MotionOptions approach = c.approach, pick = c.pick;
                 return [model, gear, approach, pick](const JointVector& a, const JointVector& b, solvers::Segment kind) {
                   return 1e6 * gear->total(model->move(a, b, kind == solvers::Segment::Pick ? pick : approach).cubic_load);  // a dwell turns no gear
                 };
               }});
  return m;
}

const CostModelInfo* find(const std::string& name) {
  for (const auto& m : cost_models())
    if (m.name == name) return &m;
  return nullptr;
}

std::string joined(const std::vector<std::string>& names) { return fmt::format("{}", fmt::join(names, ", ")); }

}  // namespace

const std::vector<CostModelInfo>& cost_models() {
  static const std::vector<CostModelInfo> models = make_models();
  return models;
}

std::vector<std::string> cost_model_names(bool fruit_space, bool joint_space) {
  std::vector<std::string> out;
  for (const auto& m : cost_models())
    if ((fruit_space && m.fruits) || (joint_space && m.joints)) out.push_back(m.name);
  return out;
}

const CostModelInfo& fruit_cost_model(const std::string& name, const InputError::Where& where) {
  const auto allowed = cost_model_names(true, false);
  const CostModelInfo* m = find(name);
  if (m && m->fruits) return *m;
  if (m)
    throw InputError(where, name, "a joint-space objective: it needs a robot and the fruits' IK waypoints",
                     joined(allowed) + " (joint-space objectives: pickopt plan, or task: plan)");
  throw InputError(where, name, "unknown objective" + did_you_mean(name, cost_model_names(true, true)), joined(allowed));
}

const CostModelInfo& joint_cost_model(const std::string& name, const InputError::Where& where) {
  const auto allowed = cost_model_names(false, true);
  const CostModelInfo* m = find(name);
  if (m && m->joints) return *m;
  throw InputError(where, name, (m ? "not a joint-space objective" : "unknown objective") + did_you_mean(name, allowed), joined(allowed));
}

}  // namespace pickopt::experiments
