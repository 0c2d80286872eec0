// Rated-power joint weights (Ma et al. 2023 Table 3) and rotor life angles (section 6).
#include "pickopt/core/errors.hpp"
#include "pickopt/core/robot_io.hpp"
#include "pickopt/energy/joint_weights.hpp"
#include "pickopt_test.hpp"

namespace pickopt::energy {
namespace {

TEST(JointWeights, RatedPowerWeightsOfRocr6MatchMaTable3) {
  // Ma et al. 2023 Table 3 prints 0.20, 0.20, 0.118, 0.059, 0.059, 0.059: rated power / 1000 W
  const auto w = rated_power_weights(load_robot("rocr6"));
  ASSERT_EQ(w.size(), 6);
  const double table3[] = {0.200, 0.200, 0.118, 0.059, 0.059, 0.059};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(w[i], table3[i], 1e-15) << "joint " << i + 1;
}

TEST(JointWeights, SumNormalisationIsANamedOptionNotMasTable) {
  const auto w = rated_power_weights(load_robot("rocr6"), WeightNormalisation::Sum);
  const double total = 200 + 200 + 118 + 59 + 59 + 59;  // 695 W
  EXPECT_NEAR(w[0], 200 / total, 1e-15);  // 0.2878: 1.44 x Ma's 0.200
  EXPECT_NEAR(w.sum(), 1.0, 1e-15);
  EXPECT_EQ(to_string(WeightNormalisation::Sum), "sum");
}

TEST(JointWeights, TheRobotFileNamesTheReferencePower) {
  RobotModel r = load_robot("rocr6");
  r.weight_reference_power_w = 500;
  EXPECT_NEAR(rated_power_weights(r)[0], 0.4, 1e-15);
  r.joints[1].rated_power_w = -5;
  EXPECT_THROW(rated_power_weights(r), InputError);
}

TEST(JointWeights, ZeroPowersAreRejected) {
  RobotModel r = load_robot("rocr6");
  for (auto& j : r.joints) j.rated_power_w = 0;
  EXPECT_THROW(rated_power_weights(r), InputError);
}

TEST(RotorLife, LifeAnglesMatchMaSection6) {
  // 1000 h at 1000 rpm (inner) and 30 rpm (outer): 2.16e10 and 6.48e8 degrees.
  EXPECT_DOUBLE_EQ(rotor_life_angle_deg(1000, 1000), 2.16e10);
  EXPECT_DOUBLE_EQ(rotor_life_angle_deg(30, 1000), 6.48e8);
  EXPECT_DOUBLE_EQ(rotor_loss_ratio(6.48e4, 6.48e8), 1e-4);
}

}  // namespace
}  // namespace pickopt::energy
