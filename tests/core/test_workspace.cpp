// Monte Carlo workspace: Zhang Fig. 11 plane radii shrink with height, Ma eq. 2 SLI.
#include <cmath>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/robot_io.hpp"
#include "pickopt/core/workspace.hpp"
#include "pickopt_test.hpp"

namespace pickopt {
namespace {

TEST(Workspace, SliOfMasPrintedFiguresIsCorrectedValue) {
  // Ma eq. 2 with L = 980 mm and a 720 mm sphere: 0.8444 (the paper prints 0.8507; see papers/README.md).
  const double v = 4.0 / 3.0 * M_PI * std::pow(720.0, 3);
  EXPECT_NEAR(v, 1.5635e9, 1e5);
  EXPECT_NEAR(structural_length_index(980.0, v), 0.8444, 5e-5);
  EXPECT_THROW(structural_length_index(1.0, 0.0), InfeasibleError);
}

TEST(Workspace, AuboPlaneRadiiShrinkWithHeightLikeZhangFig11) {
  WorkspaceOptions opt;
  opt.samples = 200000;
  opt.seed = 11;
  const std::vector<double> h{0.40, 0.55, 0.60, 0.71, 0.80, 0.92};
  const double zhang[] = {0.87, 0.81, 0.80, 0.70, 0.61, 0.47};  // Zhang et al. 2024, Fig. 11 (a)-(f)
  const WorkspaceSummary s = summarize_workspace(load_robot("aubo_i5"), opt, h);
  ASSERT_EQ(s.planes.size(), h.size());
  for (std::size_t i = 0; i < h.size(); ++i) {
    EXPECT_NEAR(s.planes[i].radius_m, zhang[i], 0.03) << "height " << h[i];
    if (i > 0) {
      EXPECT_LT(s.planes[i].radius_m, s.planes[i - 1].radius_m);
    }
  }
  // The flange cannot be farther from the shoulder than the sum of the links after it.
  EXPECT_LT(s.max_reach_m, 0.1215 + 0.408 + 0.376 + 0.1025 + 0.094);
  EXPECT_GT(s.max_reach_m, 0.88);
}

TEST(Workspace, Rocr6ReachAndSliAreConsistentWithMa) {
  WorkspaceOptions opt;
  opt.samples = 100000;
  const WorkspaceSummary s = summarize_workspace(load_robot("rocr6"), opt, {});
  EXPECT_NEAR(s.max_reach_m, 0.72, 0.01);         // Ma: 720 mm sphere
  EXPECT_NEAR(s.link_length_sum_m, 0.98, 1e-12);  // Ma: L = 980 mm
  EXPECT_NEAR(s.sli, 0.8444, 0.01);
  EXPECT_GT(s.volume_m3, 0.0);
  EXPECT_LT(s.volume_m3, s.sphere_volume_m3);
}

TEST(Workspace, SameSeedSameCloudDifferentSeedDifferentCloud) {
  const RobotModel r = load_robot("aubo_i5");
  WorkspaceOptions a;
  a.samples = 1000;
  WorkspaceOptions b = a;
  b.seed = 2;
  const auto c1 = sample_workspace(r, a), c2 = sample_workspace(r, a), c3 = sample_workspace(r, b);
  EXPECT_EQ(c1.points.front(), c2.points.front());
  EXPECT_EQ(c1.points.back(), c2.points.back());
  EXPECT_NE(c1.points.front(), c3.points.front());
}

}  // namespace
}  // namespace pickopt
