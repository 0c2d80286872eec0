// The fk / ik / robots / workspace command-line contract and its errors.
#include <gmock/gmock.h>
#include <nlohmann/json.hpp>

#include <fstream>

#include "pickopt_test.hpp"

namespace pickopt {
namespace {

using ::testing::HasSubstr;
using test::run_pickopt;

TEST(CliFk, JsonContract) {
  const auto r = run_pickopt({"fk", "--robot", "aubo_i5", "--joints", "0,0,0,0,0,0", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["robot"], "aubo_i5");
  ASSERT_EQ(j["T"].size(), 16u);
  EXPECT_NEAR(j["T"][3].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(j["T"][7].get<double>(), -0.2155, 1e-12);
  EXPECT_NEAR(j["T"][11].get<double>(), 1.0085, 1e-12);
  EXPECT_EQ(j["T"][15].get<double>(), 1.0);
}

TEST(CliFk, NanJointIsAClearError) {
  const auto r = run_pickopt({"fk", "--robot", "aubo_i5", "--joints", "0,nan,0,0,0,0", "--format", "json"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.err, HasSubstr("--joints"));
  EXPECT_THAT(r.err, HasSubstr("nan"));
  EXPECT_TRUE(r.out.empty());
}

TEST(CliFk, WrongJointCountAndUnknownRobot) {
  auto r = run_pickopt({"fk", "--robot", "aubo_i5", "--joints", "0,0,0"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.err, HasSubstr("exactly 6"));
  r = run_pickopt({"fk", "--robot", "ur5", "--joints", "0,0,0,0,0,0"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.err, HasSubstr("unknown robot"));
  EXPECT_THAT(r.err, HasSubstr("aubo_i5"));
}

TEST(CliFk, RobotYamlFileErrorsNameFileAndLine) {
  const auto path = std::filesystem::temp_directory_path() / "pickopt_bad_robot.yaml";
  {
    std::ofstream f(path);
    f << "name: bad\nconvention: modified\ndh:\n  - [0, 0, 180]\n";
  }
  const auto r = run_pickopt({"fk", "--robot", path.string(), "--joints", "0"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.err, HasSubstr(path.string() + ":4"));
  EXPECT_THAT(r.err, HasSubstr("dh[0]"));
  std::filesystem::remove(path);
}

TEST(CliIk, RoundTripThroughTheJsonContract) {
  const auto f = run_pickopt({"fk", "--robot", "aubo_i5", "--joints", "0.1,-0.2,0.3,-0.4,0.5,-0.6", "--format", "json"});
  ASSERT_EQ(f.exit_code, 0) << f.err;
  std::string pose;
  const auto fk_json = nlohmann::json::parse(f.out);
  for (const auto& v : fk_json["T"]) {
    if (!pose.empty()) pose.append(",");
    pose.append(nlohmann::json(v.get<double>()).dump());
  }
  const auto r = run_pickopt({"ik", "--robot", "aubo_i5", "--pose", pose, "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["solutions"].is_array());
  EXPECT_GE(j["solutions"].size(), 4u);
  EXPECT_TRUE(j["reason"].is_string());
  bool found = false;
  const double q[] = {0.1, -0.2, 0.3, -0.4, 0.5, -0.6};
  for (const auto& s : j["solutions"]) {
    double d = 0;
    for (int i = 0; i < 6; ++i) d += std::abs(s[static_cast<std::size_t>(i)].get<double>() - q[i]);
    found = found || d < 1e-6;
  }
  EXPECT_TRUE(found);
}

TEST(CliIk, NonRotationPoseIsRejected) {
  const auto r = run_pickopt({"ik", "--robot", "aubo_i5", "--pose", "2,0,0,0, 0,1,0,0, 0,0,1,0.5, 0,0,0,1"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.err, HasSubstr("--pose"));
  EXPECT_THAT(r.err, HasSubstr("rotation"));
}

TEST(CliIk, UnreachablePoseGivesEmptySolutionsAndAReason) {
  const auto r = run_pickopt({"ik", "--robot", "aubo_i5", "--pose", "1,0,0,3, 0,1,0,0, 0,0,1,0.5, 0,0,0,1", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["solutions"].empty());
  EXPECT_THAT(j["reason"].get<std::string>(), HasSubstr("unreachable"));
}

TEST(CliRobots, ListsTheShippedDescriptions) {
  const auto r = run_pickopt({"robots", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["robots"].size(), 3u);
  EXPECT_EQ(j["robots"][0]["name"], "aubo_i5");
}

TEST(CliWorkspace, JsonHasPlaneRadiiAndSli) {
  const auto r = run_pickopt({"workspace", "--robot", "aubo_i5", "--height", "0.6", "--samples", "20000", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["planes"].size(), 1u);
  EXPECT_NEAR(j["planes"][0]["radius_m"].get<double>(), 0.80, 0.05);
  EXPECT_GT(j["sli"].get<double>(), 0.5);
}

TEST(Cli, VersionAndHelp) {
  auto r = run_pickopt({"--version"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr("pickopt 0.1.0"));
  r = run_pickopt({"--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* sub : {"fk", "ik", "workspace", "robots", "solve", "solvers", "run", "bench"}) EXPECT_THAT(r.out, HasSubstr(sub));
  r = run_pickopt({"frobnicate"});
  EXPECT_NE(r.exit_code, 0);
}

}  // namespace
}  // namespace pickopt
