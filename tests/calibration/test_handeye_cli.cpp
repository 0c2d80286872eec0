// `pickopt handeye` command line: the JSON contract, the table, and clear errors with exit codes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "pickopt/calibration/handeye.hpp"
#include "pickopt/calibration/handeye_synthetic.hpp"
#include "pickopt_test.hpp"

namespace pc = pickopt::calibration;
namespace fs = std::filesystem;
using pickopt::test::run_pickopt;

namespace {

class HandEyeCli : public pickopt::test::TempDirTest {
 protected:
  HandEyeCli() : TempDirTest("pickopt_handeye_cli") {}
};

std::string cells(const Eigen::Isometry3d& t) {
  const Eigen::Quaterniond q(t.linear());
  return fmt::format("{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}", t.translation().x(), t.translation().y(),
                     t.translation().z(), q.x(), q.y(), q.z(), q.w());
}

pc::SyntheticHandEyeSpec eye_in_hand_spec() {
  pc::SyntheticHandEyeSpec s;
  s.setup = pc::HandEyeSetup::EyeInHand;
  s.X.linear() = Eigen::AngleAxisd(1.3, Eigen::Vector3d(0.2, 0.4, -0.9).normalized()).toRotationMatrix();
  s.X.translation() = Eigen::Vector3d(0.03, -0.05, 0.12);
  s.Z.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()).toRotationMatrix();
  s.Z.translation() = Eigen::Vector3d(0.7, 0.0, -0.1);
  s.pairs = 12;
  return s;
}

std::string pair_csv(const std::vector<pc::PosePair>& pairs) {
  std::string text = "fx,fy,fz,fqx,fqy,fqz,fqw,mx,my,mz,mqx,mqy,mqz,mqw\n";
  for (const auto& p : pairs) text += cells(p.flange_in_base) + "," + cells(p.marker_in_camera) + "\n";
  return text;
}

Eigen::Matrix3d rotation_of(const nlohmann::json& r) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 9; ++i) m(i / 3, i % 3) = r.at(static_cast<std::size_t>(i)).get<double>();
  return m;
}

}  // namespace

TEST_F(HandEyeCli, JsonContractOnSyntheticCsv) {
  const auto spec = eye_in_hand_spec();
  pickopt::Rng rng(21, 0);
  const auto path = write("pairs.csv", pair_csv(pc::make_synthetic_pose_pairs(spec, rng)));
  const auto res = run_pickopt({"handeye", "--poses", path, "--setup", "eye-in-hand", "--method", "shah", "--format", "json"});
  ASSERT_EQ(res.exit_code, 0) << res.err;
  const auto j = nlohmann::json::parse(res.out);
  EXPECT_EQ(j.at("method"), "shah");
  EXPECT_EQ(j.at("setup"), "eye-in-hand");
  ASSERT_EQ(j.at("R").size(), 9u);
  ASSERT_EQ(j.at("t").size(), 3u);
  ASSERT_EQ(j.at("quaternion").size(), 4u);
  const Eigen::Matrix3d R = rotation_of(j.at("R"));
  EXPECT_LT((R - spec.X.linear()).norm(), 1e-9);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(j.at("t")[static_cast<std::size_t>(k)].get<double>(), spec.X.translation()(k), 1e-9);
  const auto& q = j.at("quaternion");
  const Eigen::Quaterniond qq(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(), q[3].get<double>());
  EXPECT_GE(qq.w(), 0.0);
  EXPECT_LT((qq.toRotationMatrix() - R).norm(), 1e-9);
  EXPECT_LT((rotation_of(j.at("Z").at("R")) - spec.Z.linear()).norm(), 1e-9);
  EXPECT_NEAR(j.at("Z").at("t")[0].get<double>(), 0.7, 1e-9);
  EXPECT_LT(j.at("rotation_spread_deg").get<double>(), 1e-7);
  EXPECT_LT(j.at("translation_spread_m").get<double>(), 1e-9);
  ASSERT_EQ(j.at("inliers").size(), 12u);
  for (const auto& v : j.at("inliers")) EXPECT_EQ(v.get<int>(), 1);
}

TEST_F(HandEyeCli, SetOptionsReachTheMethodAndTheTableFormatReads) {
  const auto spec = eye_in_hand_spec();
  pickopt::Rng rng(22, 0);
  const auto path = write("pairs.csv", pair_csv(pc::make_synthetic_pose_pairs(spec, rng)));
  auto res = run_pickopt({"handeye", "--poses", path, "--setup", "eye-in-hand", "--method", "park", "--set", "motions=consecutive",
                          "--set", "outlier_k=4", "--format", "json"});
  ASSERT_EQ(res.exit_code, 0) << res.err;
  const auto j = nlohmann::json::parse(res.out);
  EXPECT_EQ(j.at("options").at("motions"), "consecutive");
  EXPECT_EQ(j.at("options").at("outlier_k"), "4");
  EXPECT_LE(j.at("motions_used").get<int>(), 11);
  res = run_pickopt({"handeye", "--poses", path, "--setup", "eye-in-hand", "--method", "tsai"});
  ASSERT_EQ(res.exit_code, 0) << res.err;
  EXPECT_NE(res.out.find("X = camera pose in the flange frame"), std::string::npos) << res.out;
  EXPECT_NE(res.out.find("Z = marker pose in the robot base frame"), std::string::npos) << res.out;
  EXPECT_NE(res.out.find("12 of 12 pose pairs inliers"), std::string::npos) << res.out;
}

TEST_F(HandEyeCli, ClearErrorsAndExitCodes) {
  const auto spec = eye_in_hand_spec();
  pickopt::Rng rng(23, 0);
  const auto pairs = pc::make_synthetic_pose_pairs(spec, rng);
  const auto path = write("pairs.csv", pair_csv(pairs));
  auto res = run_pickopt({"handeye", "--poses", (dir_ / "missing.json").string(), "--setup", "eye-to-hand", "--method", "park"});
  EXPECT_EQ(res.exit_code, 2);
  EXPECT_NE(res.err.find("not found"), std::string::npos) << res.err;
  res = run_pickopt({"handeye", "--poses", path, "--setup", "eye-to-hand", "--method", "horaud"});
  EXPECT_EQ(res.exit_code, 2);
  EXPECT_NE(res.err.find("tsai|park|daniilidis|shah|ceres"), std::string::npos) << res.err;
  res = run_pickopt({"handeye", "--poses", path, "--setup", "hand-in-eye", "--method", "park"});
  EXPECT_EQ(res.exit_code, 2);
  EXPECT_NE(res.err.find("eye-in-hand|eye-to-hand"), std::string::npos) << res.err;
  res = run_pickopt({"handeye", "--poses", path, "--setup", "eye-in-hand", "--method", "ceres", "--set", "loss=l1"});
  EXPECT_EQ(res.exit_code, 2);
  EXPECT_NE(res.err.find("none|huber|cauchy|soft-l1"), std::string::npos) << res.err;
  res = run_pickopt({"handeye", "--poses", path, "--setup", "eye-in-hand", "--method", "park", "--set", "refit"});
  EXPECT_EQ(res.exit_code, 2);
  const auto two = write("two.csv", pair_csv({pairs[0], pairs[1]}));
  res = run_pickopt({"handeye", "--poses", two, "--setup", "eye-in-hand", "--method", "park"});
  EXPECT_EQ(res.exit_code, 2);
  EXPECT_NE(res.err.find("at least 3"), std::string::npos) << res.err;
  const auto broken = write("broken.json", "[[[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],\n[[1,0,0,0]");
  res = run_pickopt({"handeye", "--poses", broken, "--setup", "eye-in-hand", "--method", "park"});
  EXPECT_EQ(res.exit_code, 2);
  EXPECT_NE(res.err.find("broken.json:2"), std::string::npos) << res.err;
  // Rotations about one axis only: a well-formed request that cannot be solved.
  std::vector<pc::PosePair> flat;
  for (int k = 0; k < 6; ++k) {
    Eigen::Isometry3d f = Eigen::Isometry3d::Identity();
    f.linear() = Eigen::AngleAxisd(0.5 * k, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    f.translation() = Eigen::Vector3d(0.5, 0.05 * k, 0.3);
    flat.push_back({f, (f * spec.X).inverse() * spec.Z});
  }
  res = run_pickopt({"handeye", "--poses", write("flat.csv", pair_csv(flat)), "--setup", "eye-in-hand", "--method", "tsai"});
  EXPECT_EQ(res.exit_code, 3) << res.err;
  EXPECT_NE(res.err.find("axes"), std::string::npos) << res.err;
  // --help lists the methods and their options from the registry.
  res = run_pickopt({"handeye", "--help"});
  EXPECT_EQ(res.exit_code, 0);
  EXPECT_NE(res.out.find("daniilidis"), std::string::npos);
  EXPECT_NE(res.out.find("sigma_rotation_deg"), std::string::npos);
}

TEST_F(HandEyeCli, MoveItDataThroughTheCommandLine) {
  PICKOPT_REQUIRE_DATA(path, "calibration/moveit_calibration/pose_samples.json");
  const auto res = run_pickopt({"handeye", "--poses", path, "--setup", "eye-to-hand", "--method", "daniilidis", "--format", "json"});
  ASSERT_EQ(res.exit_code, 0) << res.err;
  const auto j = nlohmann::json::parse(res.out);
  const Eigen::Vector3d t(j.at("t")[0].get<double>(), j.at("t")[1].get<double>(), j.at("t")[2].get<double>());
  EXPECT_TRUE(t.isApprox(Eigen::Vector3d(0.659, -0.249, 0.830), 0.01)) << t.transpose();
  EXPECT_EQ(j.at("inliers").size(), 50u);
  EXPECT_EQ(j.at("X_is"), "camera pose in the robot base frame");
}
