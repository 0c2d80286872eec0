#include "pickopt/energy/joint_weights.hpp"

#include "pickopt/core/errors.hpp"

namespace pickopt::energy {

Eigen::VectorXd rated_power_weights(const RobotModel& robot) {
  Eigen::VectorXd w(static_cast<Eigen::Index>(robot.joints.size()));
  double total = 0;
  for (std::size_t i = 0; i < robot.joints.size(); ++i) {
    w[static_cast<Eigen::Index>(i)] = robot.joints[i].rated_power_w;
    total += robot.joints[i].rated_power_w;
  }
  if (!(total > 0))
    throw InputError({robot.source, 0, "rated_power_w"}, std::to_string(total), "rated powers must sum to a positive value", "> 0 W");
  return w / total;  // Ma et al. 2023, Table 3
}

double rotor_life_angle_deg(double rated_speed_rpm, double life_h) {
  return rated_speed_rpm * 60.0 * life_h * 360.0;  // Ma et al. 2023, section 6 (1000 rpm, 1000 h -> 2.16e10 deg)
}

double rotor_loss_ratio(double accumulated_travel_deg, double life_angle_deg) {
  return accumulated_travel_deg / life_angle_deg;  // Ma et al. 2023, eq. 7
}

}  // namespace pickopt::energy
