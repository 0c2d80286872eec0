// URDF import: the AUBO-i5 URDF chain against the independent D-H model (FK and Jacobian), fixed-joint
// folding and continuous limits on a hand-computed arm, and the InputErrors of bad files and requests.
#include <fmt/format.h>
#include <gmock/gmock.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <unistd.h>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/rng.hpp"
#include "pickopt/core/robot_io.hpp"
#include "pickopt_test.hpp"

namespace pickopt {
namespace {

using test::poses_near;
using ::testing::HasSubstr;

/// A URDF written to a temporary file for one test, removed afterwards.
class TempUrdf {
 public:
  explicit TempUrdf(const std::string& text) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = (std::filesystem::temp_directory_path() /
             ("pickopt_" + std::string(info->name()) + "_" + std::to_string(::getpid()) + ".urdf"))
                .string();
    std::ofstream(path_) << text;
  }
  ~TempUrdf() { std::filesystem::remove(path_); }
  TempUrdf(const TempUrdf&) = delete;
  TempUrdf& operator=(const TempUrdf&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::optional<InputError> input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  return std::nullopt;
}

JointVector random_q(Rng& rng, std::size_t n, double lo, double hi) {
  JointVector q(static_cast<Eigen::Index>(n));
  for (Eigen::Index i = 0; i < q.size(); ++i) q[i] = rng.uniform(lo, hi);
  return q;
}

// world -fixed(z 0.5, yaw 90 deg)-> base -j1 revolute z-> l1 -j2 continuous z at x 1-> l2 -fixed(x 0.3)-> tool0
const char* const kPlanarArm = R"(<?xml version="1.0"?>
<robot name="planar2">
  <link name="world"/> <link name="base"/> <link name="l1"/> <link name="l2"/> <link name="tool0"/>
  <joint name="mount" type="fixed"><parent link="world"/><child link="base"/>
    <origin xyz="0 0 0.5" rpy="0 0 1.5707963267948966"/></joint>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 2"/>
    <limit lower="-2" upper="2.5" effort="10" velocity="1.5"/></joint>
  <joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/><axis xyz="0 0 1"/>
    <origin xyz="1 0 0"/></joint>
  <joint name="flange" type="fixed"><parent link="l2"/><child link="tool0"/><origin xyz="0.3 0 0"/></joint>
</robot>
)";

// base -j1 (z)-> l1 -j2 (z, x 1)-> l2 -fixed (x 0.3)-> tool0; a camera fixed to l1 off the chain (z 0.2, roll 90 deg).
const char* const kInertialArm = R"(<?xml version="1.0"?>
<robot name="inertial2">
  <link name="base"><inertial><mass value="9"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="l1"><inertial><origin xyz="0.1 0 0"/><mass value="2"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial></link>
  <link name="cam"><inertial><origin xyz="0.05 0 0"/><mass value="1"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.003"/></inertial></link>
  <link name="l2"><inertial><origin xyz="0.4 0 0"/><mass value="3"/>
    <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.006"/></inertial></link>
  <link name="tool0"><inertial><origin xyz="0 0 0.1"/><mass value="0.5"/>
    <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link>
  <joint name="j1" type="continuous"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/></joint>
  <joint name="cam_mount" type="fixed"><parent link="l1"/><child link="cam"/><origin xyz="0 0 0.2" rpy="1.5707963267948966 0 0"/></joint>
  <joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/><axis xyz="0 0 1"/><origin xyz="1 0 0"/></joint>
  <joint name="flange" type="fixed"><parent link="l2"/><child link="tool0"/><origin xyz="0.3 0 0"/></joint>
</robot>
)";

Eigen::Matrix3d parallel_axis(double m, const Eigen::Vector3d& d) {
  return m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
}

TEST(UrdfChain, InertialsOfFixedLinksAreLumpedIntoTheMovingLinkInItsChainFrame) {
  const TempUrdf f(kInertialArm);
  const RobotModel r = load_urdf_chain(f.path(), "base", "tool0");
  ASSERT_EQ(r.dof(), 2u);
  // Joint 1: l1 (2 kg at x 0.1) + the camera (1 kg; roll 90 deg turns its diag(1, 2, 3) g m^2 into diag(1, 3, 2)).
  const LinkInertial& a = r.joints[0].link;
  EXPECT_TRUE(a.known);
  EXPECT_DOUBLE_EQ(a.mass_kg, 3);
  const Eigen::Vector3d c1(0.1, 0, 0), cc(0.05, 0, 0.2), com = (2 * c1 + cc) / 3;
  EXPECT_LT((a.com_m - com).norm(), 1e-15);
  const Eigen::Matrix3d ia = Eigen::Vector3d(0.01, 0.02, 0.03).asDiagonal(), ic = Eigen::Vector3d(0.001, 0.003, 0.002).asDiagonal();
  const Eigen::Matrix3d expected_a = ia + parallel_axis(2, c1 - com) + ic + parallel_axis(1, cc - com);
  EXPECT_LT((a.inertia_kg_m2 - expected_a).cwiseAbs().maxCoeff(), 1e-15);
  // Joint 2: the chain frame is tool0's (post = x 0.3), so l2's centre of mass is at x 0.4 - 0.3.
  const LinkInertial& b = r.joints[1].link;
  EXPECT_DOUBLE_EQ(b.mass_kg, 3.5);
  const Eigen::Vector3d c2(0.1, 0, 0), ct(0, 0, 0.1), com_b = (3 * c2 + 0.5 * ct) / 3.5;
  EXPECT_LT((b.com_m - com_b).norm(), 1e-15);
  const Eigen::Matrix3d expected_b = Eigen::Matrix3d(Eigen::Vector3d(0.004, 0.005, 0.006).asDiagonal()) + parallel_axis(3, c2 - com_b) +
                                     0.0001 * Eigen::Matrix3d::Identity() + parallel_axis(0.5, ct - com_b);
  EXPECT_LT((b.inertia_kg_m2 - expected_b).cwiseAbs().maxCoeff(), 1e-15);
  // Without <inertial> tags nothing is known.
  const TempUrdf g(kPlanarArm);
  for (const JointSpec& j : load_urdf_chain(g.path(), "world", "tool0").joints) EXPECT_FALSE(j.link.known) << j.name;
}

TEST(UrdfChain, AuboInertialsAreTheUrdfsInTheirLinkFrames) {
  PICKOPT_REQUIRE_DATA(urdf, "robots/aubo_i5.urdf");
  const RobotModel u = load_urdf_chain(urdf, "aubo_base", "wrist3_Link");
  EXPECT_DOUBLE_EQ(u.joints[1].link.mass_kg, 10.836261);
  EXPECT_LT((u.joints[1].link.com_m - Eigen::Vector3d(0.2040, 0, 0.006603)).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(u.joints[1].link.inertia_kg_m2(1, 1), 0.432805);
  EXPECT_DOUBLE_EQ(u.joints[5].link.mass_kg, 0.1978);
}

TEST(UrdfChain, AuboFkEqualsTheDhModelFor1000RandomConfigurations) {
  PICKOPT_REQUIRE_DATA(urdf, "robots/aubo_i5.urdf");
  const RobotModel u = load_urdf_chain(urdf, "aubo_base", "wrist3_Link");
  const RobotModel dh = load_robot("aubo_i5");
  ASSERT_EQ(u.dof(), 6u);
  Rng rng(11);
  double worst = 0;
  for (int k = 0; k < 1000; ++k) {
    const JointVector q = random_q(rng, 6, -2 * M_PI, 2 * M_PI);
    const Eigen::Isometry3d a = fk(u, q), b = fk(dh, q);
    ASSERT_TRUE(poses_near(a, b, 1e-9)) << "k = " << k;
    worst = std::max(worst, (a.matrix() - b.matrix()).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(UrdfChain, AuboJacobianEqualsTheDhModel) {
  PICKOPT_REQUIRE_DATA(urdf, "robots/aubo_i5.urdf");
  const RobotModel u = load_urdf_chain(urdf, "aubo_base", "wrist3_Link");
  const RobotModel dh = load_robot("aubo_i5");
  Rng rng(12);
  for (int k = 0; k < 300; ++k) {
    const JointVector q = random_q(rng, 6, -M_PI, M_PI);
    const double diff = (jacobian(u, q) - jacobian(dh, q)).cwiseAbs().maxCoeff();
    ASSERT_LT(diff, 1e-9) << "k = " << k;
  }
}

TEST(UrdfChain, AuboZeroPoseAndJointSpecsComeFromTheUrdf) {
  PICKOPT_REQUIRE_DATA(urdf, "robots/aubo_i5.urdf");
  const RobotModel u = load_urdf_chain(urdf, "aubo_base", "wrist3_Link");
  EXPECT_EQ(u.name, "aubo_i5");
  EXPECT_EQ(u.source, urdf);
  EXPECT_FALSE(u.analytic_ik);
  EXPECT_TRUE(u.dh.empty());
  const Eigen::Vector3d p = fk(u, JointVector::Zero(6)).translation();
  EXPECT_NEAR(p.x(), 0.0, 1e-12);  // shared/data/README.md: flange at (0, -0.2155, 1.0085) m at q = 0
  EXPECT_NEAR(p.y(), -0.2155, 1e-12);
  EXPECT_NEAR(p.z(), 1.0085, 1e-12);
  const std::vector<std::string> names{"shoulder_joint", "upperArm_joint", "foreArm_joint",
                                       "wrist1_joint",   "wrist2_joint",   "wrist3_joint"};
  ASSERT_EQ(u.joints.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(u.joints[i].name, names[i]);
    EXPECT_NEAR(u.joints[i].lower_rad, -2 * M_PI, 1e-12);
    EXPECT_NEAR(u.joints[i].upper_rad, 2 * M_PI, 1e-12);
    EXPECT_DOUBLE_EQ(u.joints[i].max_velocity_rad_s, i < 3 ? 2.5964 : 3.1105);
    EXPECT_EQ(u.joints[i].max_acceleration_rad_s2, 0.0);  // unknown in URDF
    EXPECT_EQ(u.joints[i].rated_power_w, 0.0);
    EXPECT_EQ(u.joints[i].gear_ratio, 1.0);
  }
  // The fixed world joint above aubo_base folds into the first joint: same kinematics from "world".
  const RobotModel w = load_urdf_chain(urdf, "world", "wrist3_Link");
  Rng rng(13);
  for (int k = 0; k < 50; ++k) {
    const JointVector q = random_q(rng, 6, -M_PI, M_PI);
    ASSERT_TRUE(poses_near(fk(w, q), fk(u, q), 1e-12));
  }
}

TEST(UrdfChain, FixedJointsFoldIntoTheNeighbouringJointsAndContinuousGetsTwoTurns) {
  const TempUrdf file(kPlanarArm);
  const RobotModel r = load_urdf_chain(file.path(), "world", "tool0");
  ASSERT_EQ(r.dof(), 2u);
  EXPECT_EQ(r.name, "planar2");
  EXPECT_TRUE(r.tool.isApprox(Eigen::Isometry3d::Identity()));  // trailing fixed joint went into the last post
  EXPECT_NEAR((r.chain[1].post.translation() - Eigen::Vector3d(0.3, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((r.chain[0].axis - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-15);  // "0 0 2" normalised
  EXPECT_EQ(r.joints[0].name, "j1");
  EXPECT_DOUBLE_EQ(r.joints[0].lower_rad, -2.0);
  EXPECT_DOUBLE_EQ(r.joints[0].upper_rad, 2.5);
  EXPECT_DOUBLE_EQ(r.joints[0].max_velocity_rad_s, 1.5);
  EXPECT_DOUBLE_EQ(r.joints[1].lower_rad, -2 * M_PI);  // continuous: documented +-2 pi
  EXPECT_DOUBLE_EQ(r.joints[1].upper_rad, 2 * M_PI);
  for (const auto& [a, b] : std::vector<std::pair<double, double>>{{0, 0}, {0.4, -1.1}, {-1.9, 2.7}}) {
    JointVector q(2);
    q << a, b;
    const Eigen::Isometry3d t = fk(r, q);
    const double h1 = M_PI / 2 + a, h2 = M_PI / 2 + a + b;  // mount yaw 90 deg
    EXPECT_NEAR(t.translation().x(), std::cos(h1) + 0.3 * std::cos(h2), 1e-12);
    EXPECT_NEAR(t.translation().y(), std::sin(h1) + 0.3 * std::sin(h2), 1e-12);
    EXPECT_NEAR(t.translation().z(), 0.5, 1e-12);
    EXPECT_TRUE(t.linear().isApprox(Eigen::AngleAxisd(h2, Eigen::Vector3d::UnitZ()).toRotationMatrix(), 1e-12));
  }
  // A sub-chain starting below the mount has no leading fixed transform.
  const RobotModel sub = load_urdf_chain(file.path(), "l1", "l2");
  ASSERT_EQ(sub.dof(), 1u);
  EXPECT_EQ(sub.joints[0].name, "j2");
  EXPECT_NEAR((sub.chain[0].pre.translation() - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-15);
}

TEST(UrdfChain, MissingFileIsAnInputError) {
  const std::string path = "no_such_dir/pickopt/arm.urdf";
  const auto e = input_error([&] { load_urdf_chain(path, "base", "tip"); });
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->where().file, path);
  EXPECT_EQ(e->where().key, "file");
  EXPECT_THAT(e->what(), HasSubstr("cannot open URDF file"));
}

TEST(UrdfChain, MalformedXmlIsAnInputError) {
  const TempUrdf file("<?xml version=\"1.0\"?>\n<robot name=\"broken\">\n  <link name=\"a\">\n</robot>\n");
  const auto e = input_error([&] { load_urdf_chain(file.path(), "a", "b"); });
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->where().file, file.path());
  EXPECT_EQ(e->where().key, "robot");
  EXPECT_THAT(e->what(), HasSubstr("URDF parse error"));
}

TEST(UrdfChain, InvalidUrdfStructureIsAnInputError) {
  // Well-formed XML, but the joint names a parent link that does not exist: urdfdom rejects it.
  const TempUrdf file(R"(<robot name="r"><link name="a"/><joint name="j" type="revolute"><parent link="zzz"/>
    <child link="a"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>)");
  const auto e = input_error([&] { load_urdf_chain(file.path(), "a", "a"); });
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->where().file, file.path());
  EXPECT_EQ(e->where().key, "robot");
  EXPECT_THAT(e->what(), HasSubstr("zzz"));  // urdfdom's own message is passed on
}

TEST(UrdfChain, UnknownLinksAreInputErrorsListingTheLinks) {
  const TempUrdf file(kPlanarArm);
  const auto base = input_error([&] { load_urdf_chain(file.path(), "bsae", "tool0"); });
  ASSERT_TRUE(base.has_value());
  EXPECT_EQ(base->where().file, file.path());
  EXPECT_EQ(base->where().key, "base_link");
  EXPECT_EQ(base->value(), "bsae");
  EXPECT_THAT(base->allowed(), HasSubstr("tool0"));
  EXPECT_THAT(base->allowed(), HasSubstr("world"));
  const auto tip = input_error([&] { load_urdf_chain(file.path(), "world", "tool9"); });
  ASSERT_TRUE(tip.has_value());
  EXPECT_EQ(tip->where().key, "tip_link");
  EXPECT_EQ(tip->value(), "tool9");
}

TEST(UrdfChain, MoreJointsThanAJointVectorHoldsIsAnInputError) {
  auto link = [](int i) { return fmt::format("l{}", i); };
  std::string urdf = R"(<robot name="snake"><link name="l0"/>)";
  for (int i = 1; i <= kMaxJoints + 1; ++i)
    urdf += fmt::format(R"(<link name="{1}"/><joint name="j{2}" type="continuous"><parent link="{0}"/>)"
                        R"(<child link="{1}"/><origin xyz="0.1 0 0"/><axis xyz="0 0 1"/></joint>)",
                        link(i - 1), link(i), i);
  urdf += "</robot>";
  const TempUrdf file(urdf);
  EXPECT_EQ(load_urdf_chain(file.path(), "l0", link(kMaxJoints)).dof(), static_cast<std::size_t>(kMaxJoints));
  const auto e = input_error([&] { load_urdf_chain(file.path(), "l0", link(kMaxJoints + 1)); });
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->where().key, "tip_link");
  EXPECT_THAT(e->what(), HasSubstr("too many movable joints"));
}

TEST(UrdfChain, TipAboveTheBaseOrNoMovableJointIsAnInputError) {
  const TempUrdf file(kPlanarArm);
  const auto reversed = input_error([&] { load_urdf_chain(file.path(), "tool0", "world"); });
  ASSERT_TRUE(reversed.has_value());
  EXPECT_EQ(reversed->where().key, "tip_link");
  EXPECT_THAT(reversed->what(), HasSubstr("not a descendant"));
  const auto rigid = input_error([&] { load_urdf_chain(file.path(), "l2", "tool0"); });
  ASSERT_TRUE(rigid.has_value());
  EXPECT_THAT(rigid->what(), HasSubstr("no revolute or continuous joint"));
}

TEST(UrdfChain, PrismaticJointIsAnInputErrorNamingTheJoint) {
  const TempUrdf file(R"(<robot name="gantry"><link name="a"/><link name="b"/><link name="c"/>
    <joint name="rail" type="prismatic"><parent link="a"/><child link="b"/><axis xyz="1 0 0"/>
      <limit lower="0" upper="1" effort="1" velocity="1"/></joint>
    <joint name="turn" type="revolute"><parent link="b"/><child link="c"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>)");
  const auto e = input_error([&] { load_urdf_chain(file.path(), "a", "c"); });
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->where().file, file.path());
  EXPECT_EQ(e->where().key, "rail");
  EXPECT_EQ(e->value(), "prismatic");
  // The revolute part alone is fine.
  EXPECT_EQ(load_urdf_chain(file.path(), "b", "c").dof(), 1u);
}

TEST(UrdfChain, PercentSignsInTheFileAreTextNotPrintfFormats) {
  // urdfdom passes some messages built from the file to printf as the format (fuzzer finding F7): a bad sphere
  // radius or box size containing '%' crashed the reader. urdfdom drops such a visual and loads the chain.
  const TempUrdf visual(R"(<robot name="r"><link name="a"/>
    <link name="b"><visual><geometry><sphere radius="%s%s%s%s%s%s%s%s%n"/></geometry></visual>
      <visual><geometry><box size="1 2 %s%s%s%s%s%s%n"/></geometry></visual></link>
    <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>)");
  EXPECT_EQ(load_urdf_chain(visual.path(), "a", "b").dof(), 1u);

  // A rejected file: urdfdom's message quotes the bad value with its '%' signs.
  const TempUrdf bad(R"(<robot name="r"><link name="a"/><link name="b"/>
    <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
      <limit lower="1%s%n" upper="1" effort="1" velocity="1"/></joint></robot>)");
  const auto e = input_error([&] { load_urdf_chain(bad.path(), "a", "b"); });
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->where().key, "robot");
  EXPECT_THAT(e->what(), HasSubstr("lower value (1%s%n)"));

  // Names with '%' load unchanged and are looked up as written.
  const TempUrdf named(R"(<robot name="arm 100%"><link name="base%d"/><link name="tip%s"/>
    <joint name="j%n" type="revolute"><parent link="base%d"/><child link="tip%s"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>)");
  const RobotModel m = load_urdf_chain(named.path(), "base%d", "tip%s");
  EXPECT_EQ(m.name, "arm 100%");
  ASSERT_EQ(m.joints.size(), 1u);
  EXPECT_EQ(m.joints[0].name, "j%n");
  const auto unknown = input_error([&] { load_urdf_chain(named.path(), "base%x", "tip%s"); });
  ASSERT_TRUE(unknown.has_value());
  EXPECT_EQ(unknown->value(), "base%x");
  EXPECT_THAT(unknown->allowed(), HasSubstr("base%d"));
}

}  // namespace
}  // namespace pickopt
