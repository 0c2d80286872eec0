#pragma once
// Joint weights and rotor wear (Ma et al. 2023, section 4.2 Table 3 and section 6 eq. 7).
#include <Eigen/Core>

#include "pickopt/core/robot.hpp"

namespace pickopt::energy {

/// Rated-power joint weights w_i = P_i / sum_j P_j (Ma et al. 2023, Table 3).
Eigen::VectorXd rated_power_weights(const RobotModel& robot);

/// Rotation angle (deg) a rotor can turn within its life: rpm * 60 * life_h * 360 (Ma et al. 2023, section 6).
double rotor_life_angle_deg(double rated_speed_rpm, double life_h);

/// Loss ratio S = sum |theta_c - theta_m| / alpha for one joint's accumulated travel (Ma et al. 2023, eq. 7).
double rotor_loss_ratio(double accumulated_travel_deg, double life_angle_deg);

}  // namespace pickopt::energy
