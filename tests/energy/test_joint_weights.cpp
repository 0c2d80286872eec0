// Rated-power joint weights (Ma et al. 2023 Table 3) and rotor life angles (section 6).
#include "pickopt/core/errors.hpp"
#include "pickopt/core/robot_io.hpp"
#include "pickopt/energy/joint_weights.hpp"
#include "pickopt_test.hpp"

namespace pickopt::energy {
namespace {

TEST(JointWeights, RatedPowerWeightsOfRocr6MatchMaTable3) {
  const auto w = rated_power_weights(load_robot("rocr6"));
  const double total = 200 + 200 + 118 + 59 + 59 + 59;  // 695 W
  ASSERT_EQ(w.size(), 6);
  EXPECT_NEAR(w[0], 200 / total, 1e-15);
  EXPECT_NEAR(w[2], 118 / total, 1e-15);
  EXPECT_NEAR(w[5], 59 / total, 1e-15);
  EXPECT_NEAR(w.sum(), 1.0, 1e-15);
  EXPECT_NEAR(w[0], 0.2878, 5e-5);  // Table 3 prints 0.2878 for joints 1-2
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
