// libFuzzer target: robot description YAML reader (pickopt::robot_from_yaml, core/src/robot_yaml.cpp), plus one
// forward-kinematics evaluation of the model it returns.
#include "fuzz_common.hpp"
#include "pickopt/core/robot.hpp"
#include "pickopt/core/robot_io.hpp"

namespace {
const std::vector<pickopt_fuzz::Known> kKnown = {};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = pickopt_fuzz::as_text(data, size);
  pickopt_fuzz::expect_clean(
      [&] {
        const pickopt::RobotModel m = pickopt::robot_from_yaml(text, "fuzz-robot.yaml");
        using pickopt_fuzz::require;
        require(m.dof() >= 1 && m.dof() <= static_cast<std::size_t>(pickopt::kMaxJoints), "1..kMaxJoints joints");
        require(m.joints.size() == m.dof() && m.dh.size() == m.dof(), "one joint spec and D-H row per chain joint");
        for (const auto& j : m.joints) require(j.lower_rad < j.upper_rad, "lower limit < upper limit");
        const pickopt::JointVector q = pickopt::JointVector::Zero(static_cast<Eigen::Index>(m.dof()));
        (void)pickopt::fk(m, q, true);
        (void)pickopt::within_limits(m, q);
      },
      kKnown);
  return 0;
}
