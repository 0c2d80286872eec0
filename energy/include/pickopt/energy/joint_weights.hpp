#pragma once
// Joint weights and rotor wear (Ma et al. 2023, section 4.2 Table 3 and section 6 eq. 7).
#include <Eigen/Core>

#include "pickopt/core/robot.hpp"

namespace pickopt::energy {

/// How rated powers become joint weights.
enum class WeightNormalisation {
  ReferencePower,  ///< w_i = P_i / robot.weight_reference_power_w: Ma et al. 2023 Table 3 (1000 W: 200 W -> 0.200)
  Sum,             ///< w_i = P_i / sum_j P_j (weights sum to 1; not Ma's table: 200 W of 695 W -> 0.288)
};
std::string to_string(WeightNormalisation n);

/// Rated-power joint weights. InputError naming the robot file when a power is negative or not finite, or all
/// are zero.
Eigen::VectorXd rated_power_weights(const RobotModel& robot, WeightNormalisation normalisation = WeightNormalisation::ReferencePower);

/// Rotation angle (deg) a rotor can turn within its life: rpm * 60 * life_h * 360 (Ma et al. 2023, section 6).
double rotor_life_angle_deg(double rated_speed_rpm, double life_h);

/// Loss ratio S = sum |theta_c - theta_m| / alpha for one joint's accumulated travel (Ma et al. 2023, eq. 7).
double rotor_loss_ratio(double accumulated_travel_deg, double life_angle_deg);

}  // namespace pickopt::energy
