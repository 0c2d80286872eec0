// Prints the AUBO-i5 flange height at q = 0 through the installed pickopt::core.
#include <iostream>

#include "pickopt/core/robot_io.hpp"

int main() {
  const pickopt::RobotModel r = pickopt::load_robot("aubo_i5");
  std::cout << pickopt::fk(r, pickopt::JointVector::Zero(6)).translation().z() << "\n";
  return 0;
}
