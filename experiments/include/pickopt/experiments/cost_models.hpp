#pragma once
// The cost-model registry (issue 10): every objective a picking sequence can be optimised for, by name, shared by
// `pickopt solve --objective`, `pickopt plan --objective`, `pickopt objectives` and descriptors (`problem.objective`
// of the sequence and plan tasks). Adding a model is one entry in cost_models.cpp.
//
// A model works in one or both spaces:
//   fruit space  the fruits' positions alone (a sequencing problem between fruit points: `solve`, task sequence)
//   joint space  a robot scene: each fruit is a cycle of IK waypoints (core/picking.hpp) and the model prices one
//                segment between two joint configurations (`plan`, task plan)
// TSPLIB instances bring their own cost (EDGE_WEIGHT_TYPE) and take no model.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/robot.hpp"
#include "pickopt/core/sequencing.hpp"
#include "pickopt/energy/energy_model.hpp"
#include "pickopt/energy/motion_time.hpp"
#include "pickopt/energy/wear.hpp"
#include "pickopt/solvers/joint_plan.hpp"

namespace pickopt::experiments {

/// What a joint-space model may use: the robot, Ma's joint weights and the segments' motion options.
struct JointCostContext {
  const RobotModel* robot = nullptr;
  Eigen::VectorXd weights;                ///< energy::rated_power_weights (Ma Table 3)
  energy::MotionOptions approach, pick;   ///< approach and drop-off segments at V1, the pick segment at V1 / k
  double dwell_s = 0;                     ///< the end-effector's time at each fruit (held at the pick configuration)
  energy::WearOptions wear;               ///< the reduction factor of the wear measures (gear damage's input speed)
  energy::EnergyOptions energy;           ///< the dynamics model's options (energy and wear)
};

struct CostModelInfo {
  std::string name;     ///< what users type: distance-2d, distance-3d, joint-weighted, time, energy, wear
  std::string summary;  ///< one line for listings
  std::string unit;     ///< of the cost: "m", "weighted rad", "s", "J", "ppm rated life"
  /// Fruit space: the cost matrix between fruit points (empty: joint space only).
  std::function<std::shared_ptr<const CostModel>(std::vector<Eigen::Vector3d>)> fruits;
  /// Joint space: the cost of one segment (empty: fruit space only).
  std::function<solvers::SegmentCost(const JointCostContext&)> joints;
};

/// Every registered model, in listing order.
const std::vector<CostModelInfo>& cost_models();

/// The names of the models usable in fruit space, joint space, or both (`fruit_space`, `joint_space`).
std::vector<std::string> cost_model_names(bool fruit_space, bool joint_space);

/// The model named `name` that works in the requested space; InputError at `where` naming the bad value and the
/// allowed names (and, for a joint-space model asked for in fruit space, that it needs a robot: `plan`).
const CostModelInfo& fruit_cost_model(const std::string& name, const InputError::Where& where);
const CostModelInfo& joint_cost_model(const std::string& name, const InputError::Where& where);

}  // namespace pickopt::experiments
