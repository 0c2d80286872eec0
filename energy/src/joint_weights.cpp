#include "pickopt/energy/joint_weights.hpp"

#include <cmath>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/options.hpp"

namespace pickopt::energy {

std::string to_string(WeightNormalisation n) { return n == WeightNormalisation::ReferencePower ? "reference-power" : "sum"; }

Eigen::VectorXd rated_power_weights(const RobotModel& robot, WeightNormalisation normalisation) {
  Eigen::VectorXd w(static_cast<Eigen::Index>(robot.joints.size()));
  double total = 0;
  for (std::size_t i = 0; i < robot.joints.size(); ++i) {
    const double p = robot.joints[i].rated_power_w;
    if (!std::isfinite(p) || p < 0)
      throw InputError({robot.source, 0, "joints[" + std::to_string(i) + "].rated_power_w"}, format_number(p), "a rated power must be >= 0",
                       "a power >= 0 W");
    w[static_cast<Eigen::Index>(i)] = p;
    total += p;
  }
  if (!(total > 0))
    throw InputError({robot.source, 0, "rated_power_w"}, format_number(total), "rated powers must sum to a positive value", "> 0 W");
  if (normalisation == WeightNormalisation::Sum) return w / total;
  if (!(robot.weight_reference_power_w > 0))
    throw InputError({robot.source, 0, "weight_reference_power_w"}, format_number(robot.weight_reference_power_w), "out of range", "> 0 W");
  return w / robot.weight_reference_power_w;  // Ma et al. 2023 Table 3: 200 W -> 0.200, 118 W -> 0.118, 59 W -> 0.059
}

double rotor_life_angle_deg(double rated_speed_rpm, double life_h) {
  return rated_speed_rpm * 60.0 * life_h * 360.0;  // Ma et al. 2023, section 6 (1000 rpm, 1000 h -> 2.16e10 deg)
}

double rotor_loss_ratio(double accumulated_travel_deg, double life_angle_deg) {
  return accumulated_travel_deg / life_angle_deg;  // Ma et al. 2023, eq. 7
}

}  // namespace pickopt::energy
