// Inverse dynamics, trajectory sampling and the energy of a move (issue 11): closed forms (pendulum, planar 2R
// Lagrange), energy conservation against FK potential energy, the AUBO YAML model against AUBO's URDF, bad input.
#include <gmock/gmock.h>

#include <cmath>
#include <string>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/rng.hpp"
#include "pickopt/core/robot_io.hpp"
#include "pickopt/energy/dynamics.hpp"
#include "pickopt/energy/energy_model.hpp"
#include "pickopt/energy/joint_weights.hpp"
#include "pickopt/energy/motion_time.hpp"
#include "pickopt/energy/wear.hpp"
#include "pickopt_test.hpp"

namespace pickopt::energy {
namespace {

using ::testing::HasSubstr;
constexpr double kG = 9.81;

JointVector random_q(Rng& rng, Eigen::Index n, double lo, double hi) {
  JointVector q(n);
  for (Eigen::Index i = 0; i < n; ++i) q[i] = rng.uniform(lo, hi);
  return q;
}
JointVector vec(std::initializer_list<double> v) {
  JointVector q(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) q[i++] = x;
  return q;
}

JointSpec joint(const std::string& name, double mass, const Eigen::Vector3d& com, const Eigen::Matrix3d& inertia) {
  JointSpec s;
  s.name = name;
  s.max_velocity_rad_s = 1;
  s.max_acceleration_rad_s2 = 2;
  s.max_jerk_rad_s3 = 10;
  s.gear_ratio = 100;
  s.link = {mass, com, inertia, true};
  return s;
}

/// One revolute joint with a point mass m at distance l. axis (0, -1, 0): the mass moves in the vertical x-z plane,
/// height l sin q; axis z: a horizontal plane, no gravity torque.
RobotModel pendulum(double m, double l, bool vertical) {
  RobotModel r;
  r.name = "pendulum";
  r.source = "pendulum.test";
  ChainJoint j;
  j.axis = vertical ? Eigen::Vector3d(0, -1, 0) : Eigen::Vector3d::UnitZ();
  r.chain = {j};
  r.joints = {joint("j1", m, {l, 0, 0}, Eigen::Matrix3d::Zero())};
  return r;
}

EnergyOptions mechanics_only(int points = 8) {
  EnergyOptions o;
  o.quadrature_points = points;
  o.copper_loss = false;
  o.idle_power = false;
  o.dynamics.friction = false;
  o.dynamics.rotor_inertia = false;
  o.dynamics.payload = false;
  return o;
}

// ---- closed forms ------------------------------------------------------------------------------------------
TEST(Dynamics, PendulumTorqueIsMl2QddPlusMglCosQ) {
  const double m = 1.7, l = 0.45;
  const RobotModel r = pendulum(m, l, true);
  const Dynamics dyn(r);
  Rng rng(1);
  for (int k = 0; k < 50; ++k) {
    const double q = rng.uniform(-M_PI, M_PI), qd = rng.uniform(-3, 3), qdd = rng.uniform(-5, 5);
    const double tau = dyn.torques(vec({q}), vec({qd}), vec({qdd}))[0];
    EXPECT_NEAR(tau, m * l * l * qdd + m * kG * l * std::cos(q), 1e-9) << k;
  }
  // The drive: gear_ratio^2 J_m qdd + coulomb sign(qd) + viscous qd on top, each switchable.
  RobotModel d = r;
  d.joints[0].motor = {0.07, 0.4, 2e-4, 1.5, 0.3};
  const double q = 0.4, qd = -0.8, qdd = 2.5;
  const double rigid = m * l * l * qdd + m * kG * l * std::cos(q);
  EXPECT_NEAR(Dynamics(d).torques(vec({q}), vec({qd}), vec({qdd}))[0], rigid + 100 * 100 * 2e-4 * qdd - 1.5 + 0.3 * qd, 1e-9);
  DynamicsOptions off;
  off.friction = false;
  off.rotor_inertia = false;
  EXPECT_NEAR(Dynamics(d, off).torques(vec({q}), vec({qd}), vec({qdd}))[0], rigid, 1e-9);
  // A payload at the tool point 0.2 m beyond the link's mass.
  d.payload_kg = 0.6;
  d.tool.translation() = Eigen::Vector3d(l + 0.2, 0, 0);
  EXPECT_NEAR(Dynamics(d, off).gravity_torques(vec({q}))[0], (m * l + 0.6 * (l + 0.2)) * kG * std::cos(q), 1e-9);
}

TEST(Dynamics, PlanarTwoLinkArmEqualsLagrange) {
  // Two links rotating about -y in the vertical x-z plane; inertias about the axis I1, I2 (other axes arbitrary),
  // centres of mass lc1, lc2 along the links, offset along the axis (which changes nothing in the plane).
  const double m1 = 3.2, m2 = 1.9, l1 = 0.55, lc1 = 0.27, lc2 = 0.21, I1 = 0.07, I2 = 0.03;
  RobotModel r;
  r.name = "planar2";
  ChainJoint j1, j2;
  j1.axis = j2.axis = Eigen::Vector3d(0, -1, 0);
  j2.pre.translation() = Eigen::Vector3d(l1, 0, 0);
  r.chain = {j1, j2};
  Eigen::Matrix3d in1 = Eigen::Vector3d(0.02, I1, 0.06).asDiagonal(), in2 = Eigen::Vector3d(0.01, I2, 0.025).asDiagonal();
  r.joints = {joint("shoulder", m1, {lc1, 0.04, 0}, in1), joint("elbow", m2, {lc2, -0.03, 0}, in2)};
  const Dynamics dyn(r);
  Rng rng(2);
  for (int k = 0; k < 100; ++k) {
    const JointVector q = random_q(rng, 2, -M_PI, M_PI), qd = random_q(rng, 2, -3, 3), qdd = random_q(rng, 2, -6, 6);
    const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    const double h = m2 * l1 * lc2 * s2;
    const double m11 = I1 + I2 + m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * c2);
    const double m12 = I2 + m2 * (lc2 * lc2 + l1 * lc2 * c2), m22 = I2 + m2 * lc2 * lc2;
    const double g1 = (m1 * lc1 + m2 * l1) * kG * std::cos(q[0]) + m2 * lc2 * kG * std::cos(q[0] + q[1]);
    const double g2 = m2 * lc2 * kG * std::cos(q[0] + q[1]);
    const double tau1 = m11 * qdd[0] + m12 * qdd[1] - h * (2 * qd[0] * qd[1] + qd[1] * qd[1]) + g1;
    const double tau2 = m12 * qdd[0] + m22 * qdd[1] + h * qd[0] * qd[0] + g2;
    const JointVector tau = dyn.torques(q, qd, qdd);
    EXPECT_NEAR(tau[0], tau1, 1e-9) << k;
    EXPECT_NEAR(tau[1], tau2, 1e-9) << k;
  }
}

TEST(Dynamics, AFirstJointRotatedByItsPreTransformIsTheSamePendulum) {
  // pre_1 = Rx(90 deg) turns the joint's z axis into -y of the base: the vertical pendulum again, now about RotAxis z.
  RobotModel r = pendulum(1.1, 0.35, false);
  r.chain[0].pre.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  r.chain[0].offset_rad = 0.2;  // q + offset is the angle the link turns
  for (const double q : {-1.0, 0.3, 2.0})
    EXPECT_NEAR(Dynamics(r).torques(vec({q}), vec({0.5}), vec({1.5}))[0],
                1.1 * 0.35 * 0.35 * 1.5 + 1.1 * kG * 0.35 * std::cos(q + 0.2), 1e-9);
}

TEST(Dynamics, BaseRotationTurnsGravity) {
  // The pendulum mounted upside down (base rolled 180 deg about x): the gravity torque changes sign.
  RobotModel r = pendulum(2, 0.5, true);
  r.base.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_NEAR(Dynamics(r).gravity_torques(vec({0.3}))[0], -2 * kG * 0.5 * std::cos(0.3), 1e-9);
}

TEST(MoveEnergy, HorizontalPendulumTrapezoidMatchesItsClosedForm) {
  // Horizontal plane: tau = I qdd, piecewise constant. d = 2 rad, v = 1, a = 2: t_a = 0.5 s, cruise 1.5 s, T = 2.5 s.
  const double m = 2.0, l = 0.5, inertia = m * l * l, v = 1, a = 2, ta = 0.5, T = 2.5;
  const double K = 0.07, R = 0.4, gear = 100, P0 = 30;
  RobotModel r = pendulum(m, l, false);
  r.joints[0].motor.torque_constant_nm_a = K;
  r.joints[0].motor.winding_resistance_ohm = R;
  r.idle_power_w = P0;
  const double current = inertia * a / (K * gear);
  const double copper = R * current * current * 2 * ta;  // only while accelerating and braking
  EnergyOptions per_joint;
  per_joint.regeneration = Regeneration::PerJoint;
  const MoveEnergy e = DynamicsEnergyModel(r, per_joint).move(vec({0}), vec({2}), {});
  EXPECT_DOUBLE_EQ(e.duration_s, T);
  EXPECT_NEAR(e.positive_mechanical_work_j, 0.5 * inertia * v * v, 1e-12);
  EXPECT_NEAR(e.mechanical_work_j, 0, 1e-12);  // the braking gives back what the start took
  EXPECT_NEAR(e.copper_loss_j, copper, 1e-12);
  EXPECT_NEAR(e.idle_j, P0 * T, 1e-12);
  EXPECT_NEAR(e.energy_j, P0 * T + 0.5 * inertia * v * v + copper, 1e-12);
  EXPECT_NEAR(e.energy_wh, e.energy_j / 3600, 1e-15);
  // A shared bus with P0 above the braking power never clips: the braking energy is reused.
  const MoveEnergy s = DynamicsEnergyModel(r).move(vec({0}), vec({2}), {});
  EXPECT_NEAR(s.energy_j, P0 * T + copper, 1e-12);
}

TEST(GearDamage, HorizontalPendulumTrapezoidMatchesTheRatingRuleAndAtTheRatedTorqueIsTheInnerLossRatio) {
  // tau = I a = 1 Nm while accelerating and braking (0.25 rad each of d = 2 rad), 0 while cruising:
  // integral |qd| |tau|^3 dt = |tau|^3 x (the distance covered under torque) = 1 x v^2 / a = 0.5 rad Nm^3
  const double m = 2.0, l = 0.5, v = 1, a = 2, tau = m * l * l * a, under_torque_rad = v * v / a, gear = 100;
  RobotModel r = pendulum(m, l, false);
  r.joints[0].rotor = {1000, 30, 1000, tau};  // T_N = the torque the move needs
  const MoveEnergy e = DynamicsEnergyModel(r, mechanics_only()).move(vec({0}), vec({2}), {});
  ASSERT_EQ(e.cubic_load.size(), 1);
  EXPECT_NEAR(e.cubic_load[0], tau * tau * tau * under_torque_rad, 1e-12);
  const GearDamageModel gear_model(r);
  // at tau = T_N the rating rule is Ma's inner loss ratio of the rotation made under torque (wear.hpp)
  const double inner_ratio = gear * under_torque_rad * 180 / M_PI / rotor_life_angle_deg(1000, 1000);
  EXPECT_NEAR(gear_model.damage(e.cubic_load)[0], inner_ratio, 1e-18);
  // hand: |n_in| = gear qd in rpm, t in hours, over L_n n_N T_N^3
  EXPECT_NEAR(gear_model.total(e.cubic_load), gear * 60 / (2 * M_PI) * e.cubic_load[0] / 3600 / (1000 * 1000 * tau * tau * tau), 1e-18);
  r.joints[0].rotor.rated_torque_nm = 2 * tau;  // twice the rated torque: an eighth of the damage (cubic)
  EXPECT_NEAR(GearDamageModel(r).total(e.cubic_load), inner_ratio / 8, 1e-18);
  WearOptions ma;
  ma.inner_factor = 1000;  // the loss ratios' reduction factor is the gear damage's too
  EXPECT_NEAR(GearDamageModel(r, ma).total(e.cubic_load), inner_ratio / 8 * 10, 1e-18);
  EXPECT_EQ(DynamicsEnergyModel(r, mechanics_only()).hold(vec({1}), 5).cubic_load[0], 0.0);  // standing still turns no gear
  EXPECT_THROW(gear_model.damage(JointVector::Zero(2)), std::invalid_argument);
}

TEST(GearDamage, QuadratureEqualsAFineSumOnTheAuboSCurve) {
  const RobotModel r = load_robot("aubo_i5");
  Rng rng(11);
  const JointVector a = random_q(rng, 6, -1.5, 1.5), b = random_q(rng, 6, -1.5, 1.5);
  MotionOptions s;
  s.profile = MotionProfile::SCurve;
  const DynamicsEnergyModel model(r);
  const MoveEnergy e = model.move(a, b, s);
  const SegmentTrajectory traj(r, a, b, s);
  JointVector fine = JointVector::Zero(6);
  const int steps = 20000;
  const double dt = traj.duration_s() / steps;
  for (int k = 0; k < steps; ++k) {  // midpoint rule
    const JointState st = traj.at((k + 0.5) * dt);
    const JointVector tq = model.dynamics().torques(st.q, st.qd, st.qdd);
    for (Eigen::Index i = 0; i < 6; ++i) fine[i] += dt * std::abs(st.qd[i]) * std::pow(std::abs(tq[i]), 3);
  }
  for (Eigen::Index i = 0; i < 6; ++i) EXPECT_NEAR(e.cubic_load[i], fine[i], 1e-4 * fine.maxCoeff()) << i;
  EXPECT_GT(GearDamageModel(r).total(e.cubic_load), 0);
}

TEST(GearDamage, AMissingRatedTorqueNamesTheJointAndKey) {
  RobotModel r = load_robot("aubo_i5");
  EXPECT_TRUE(has_gear_ratings(r));
  r.joints[3].rotor.rated_torque_nm = 0;
  EXPECT_FALSE(has_gear_ratings(r));
  const auto e = test::input_error([&] { GearDamageModel{r}; });
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->where().key, "joints[3].rotor.rated_torque_nm");
  EXPECT_THAT(e->what(), HasSubstr("wrist1_joint"));
  EXPECT_FALSE(has_gear_ratings(load_robot("aubo_i5_zhang2024")));
}

TEST(MoveEnergy, HorizontalPendulumSCurveMatchesItsClosedForm) {
  // j = 10, a = 2, v = 1: t_j = 0.2 s, constant acceleration 0.3 s, then cruise. tau = I qdd with qdd piecewise linear.
  const double m = 1.0, l = 0.8, inertia = m * l * l, j = 10, a = 2, v = 1, tj = 0.2, ta = 0.3;
  const double K = 0.05, R = 0.7, gear = 100;
  RobotModel r = pendulum(m, l, false);
  r.joints[0].motor.torque_constant_nm_a = K;
  r.joints[0].motor.winding_resistance_ohm = R;
  MotionOptions s_curve;
  s_curve.profile = MotionProfile::SCurve;
  EnergyOptions opt;
  opt.regeneration = Regeneration::PerJoint;
  const MoveEnergy e = DynamicsEnergyModel(r, opt).move(vec({1}), vec({-2}), s_curve);
  EXPECT_DOUBLE_EQ(e.duration_s, segment_time(r, vec({1}), vec({-2}), s_curve).time_s);
  const double integral_qdd2 = 2 * (2 * j * j * tj * tj * tj / 3 + a * a * ta);  // accelerating and braking
  EXPECT_NEAR(e.copper_loss_j, R * inertia * inertia * integral_qdd2 / (K * K * gear * gear), 1e-12);
  EXPECT_NEAR(e.positive_mechanical_work_j, 0.5 * inertia * v * v, 1e-12);
  EXPECT_NEAR(e.energy_j, e.positive_mechanical_work_j + e.copper_loss_j, 1e-12);
}

TEST(MoveEnergy, VerticalPendulumWorkIsThePotentialEnergyChangeAndHoldingCostsCopperAndIdle) {
  const double m = 1.3, l = 0.6, q0 = -0.3, q1 = 1.1;
  RobotModel r = pendulum(m, l, true);
  for (const MotionProfile p : {MotionProfile::Trapezoid, MotionProfile::SCurve}) {
    MotionOptions mo;
    mo.profile = p;
    const MoveEnergy e = DynamicsEnergyModel(r, mechanics_only()).move(vec({q0}), vec({q1}), mo);
    EXPECT_NEAR(e.mechanical_work_j, m * kG * l * (std::sin(q1) - std::sin(q0)), 1e-9);
  }
  r.joints[0].motor.torque_constant_nm_a = 0.06;
  r.joints[0].motor.winding_resistance_ohm = 0.5;
  r.idle_power_w = 40;
  const double current = m * kG * l * std::cos(0.7) / (0.06 * 100);
  const MoveEnergy h = DynamicsEnergyModel(r).hold(vec({0.7}), 3.0);
  EXPECT_NEAR(h.energy_j, (40 + 0.5 * current * current) * 3.0, 1e-12);
  EXPECT_NEAR(h.copper_loss_j, 0.5 * current * current * 3.0, 1e-12);
  EXPECT_NEAR(h.idle_j, 120, 1e-12);
  EXPECT_EQ(h.mechanical_work_j, 0.0);
  EXPECT_EQ(h.duration_s, 3.0);
}

double potential_energy(const RobotModel& r, const JointVector& q) {
  const auto frames = fk_all(r, q, false);
  double pe = 0;
  for (std::size_t i = 0; i < r.dof(); ++i) pe += r.joints[i].link.mass_kg * kG * (frames[i] * r.joints[i].link.com_m).z();
  return pe;
}

TEST(MoveEnergy, NetMechanicalWorkOfAMoveIsThePotentialEnergyChangeFromFk) {
  // Rest to rest: the kinetic energy is zero at both ends, so the integral of sum tau qd dt is m g dz of the COMs.
  for (const std::string name : {"aubo_i5", "rocr6"}) {
    const RobotModel r = load_robot(name);
    const DynamicsEnergyModel model(r, mechanics_only());
    Rng rng(3);
    for (int k = 0; k < 40; ++k) {
      const JointVector from = random_q(rng, 6, -2.5, 2.5), to = random_q(rng, 6, -2.5, 2.5);
      MotionOptions mo;
      mo.profile = k % 2 ? MotionProfile::SCurve : MotionProfile::Trapezoid;
      mo.speed_scale = rng.uniform(0.3, 1);
      const MoveEnergy e = model.move(from, to, mo);
      EXPECT_NEAR(e.mechanical_work_j, potential_energy(r, to) - potential_energy(r, from), 1e-6) << name << " " << k;
    }
  }
}

TEST(MoveEnergy, RegenerationClippingOrdersTheModels) {
  // Clipping the summed power (shared bus) never costs more than clipping each joint (no exchange), and both at least
  // the idle energy and the net work plus losses.
  const RobotModel r = load_robot("aubo_i5");
  EnergyOptions per_joint;
  per_joint.regeneration = Regeneration::PerJoint;
  const DynamicsEnergyModel bus(r), joints(r, per_joint);
  Rng rng(4);
  for (int k = 0; k < 30; ++k) {
    const JointVector from = random_q(rng, 6, -2.5, 2.5), to = random_q(rng, 6, -2.5, 2.5);
    const MoveEnergy b = bus.move(from, to, {}), j = joints.move(from, to, {});
    EXPECT_LE(b.energy_j, j.energy_j + 1e-9) << k;
    EXPECT_GE(b.energy_j, b.idle_j + b.mechanical_work_j + b.copper_loss_j - 1e-9) << k;
    EXPECT_NEAR(j.energy_j, j.idle_j + j.positive_mechanical_work_j + j.copper_loss_j, 1e-9) << k;
    EXPECT_NEAR(b.idle_j, 46 * b.duration_s, 1e-9);
    EXPECT_GT(b.copper_loss_j, 0);
  }
}

// ---- the AUBO-i5 description against AUBO's URDF ---------------------------------------------------------------
TEST(Dynamics, NativeRecursionEqualsKdlOnEveryShippedArmAndAUrdfChain) {
  // pickopt's own recursive Newton-Euler (the default) against KDL's ChainIdSolver_RNE on the same chain, 1e-9 Nm
  std::vector<RobotModel> robots{load_robot("aubo_i5"), load_robot("rocr6")};
  robots.back().payload_kg = 0.8;  // the payload enters the last body
  robots.back().tool = pose_from_xyz_rpy({0.01, -0.02, 0.15}, {0.1, 0.2, 0.3});
  if (const std::string urdf = test::shared_data("robots/aubo_i5.urdf"); !urdf.empty()) robots.push_back(load_urdf_chain(urdf, "aubo_base", "wrist3_Link"));
  for (RobotModel& r : robots) {
    r.base = pose_from_xyz_rpy({0.3, 0.1, 0.2}, {0.4, -0.3, 1.0});  // a tilted base turns gravity
    DynamicsOptions kdl;
    kdl.backend = RneBackend::Kdl;
    const Dynamics native(r), reference(r, kdl);
    Rng rng(5);
    for (int k = 0; k < 200; ++k) {
      const JointVector q = random_q(rng, 6, -3, 3), qd = random_q(rng, 6, -2, 2), qdd = random_q(rng, 6, -8, 8);
      const JointVector a = native.torques(q, qd, qdd), b = reference.torques(q, qd, qdd);
      ASSERT_LT((a - b).cwiseAbs().maxCoeff(), 1e-9) << r.name << " at " << k << ": " << a.transpose() << " vs " << b.transpose();
      ASSERT_LT((native.gravity_torques(q) - reference.gravity_torques(q)).cwiseAbs().maxCoeff(), 1e-9) << r.name;
    }
  }
}

TEST(Dynamics, AuboYamlGravityTorquesEqualTheUrdfChain) {
  PICKOPT_REQUIRE_DATA(urdf, "robots/aubo_i5.urdf");
  const RobotModel u = load_urdf_chain(urdf, "aubo_base", "wrist3_Link");
  for (const JointSpec& j : u.joints) ASSERT_TRUE(j.link.known) << j.name;
  const Dynamics from_urdf(u), from_yaml(load_robot("aubo_i5"));
  Rng rng(5);
  double worst = 0, largest = 0;
  for (int k = 0; k < 100; ++k) {
    const JointVector q = random_q(rng, 6, -2 * M_PI, 2 * M_PI);
    const JointVector a = from_urdf.gravity_torques(q), b = from_yaml.gravity_torques(q);
    worst = std::max(worst, (a - b).cwiseAbs().maxCoeff());
    largest = std::max(largest, a.cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(largest, 30);  // the shoulder carries tens of Nm: the comparison is not between zeros
  // The full dynamics agree too (the inertias, not only masses and centres of mass).
  for (int k = 0; k < 100; ++k) {
    const JointVector q = random_q(rng, 6, -M_PI, M_PI), qd = random_q(rng, 6, -2, 2), qdd = random_q(rng, 6, -5, 5);
    DynamicsOptions rigid;
    rigid.rotor_inertia = rigid.friction = false;
    ASSERT_LT((inverse_dynamics(u, q, qd, qdd, rigid) - inverse_dynamics(load_robot("aubo_i5"), q, qd, qdd, rigid)).cwiseAbs().maxCoeff(), 1e-9);
  }
}

// ---- trajectory sampling ---------------------------------------------------------------------------------------
TEST(SegmentTrajectory, StartsAndEndsAtRestOnTheTargetsWithSegmentTimesDurationAndContinuousVelocity) {
  for (const std::string name : {"aubo_i5", "rocr6"}) {
    const RobotModel r = load_robot(name);
    Rng rng(6);
    for (int k = 0; k < 200; ++k) {
      const JointVector from = random_q(rng, 6, -3, 3);
      JointVector to = random_q(rng, 6, -3, 3);
      if (k % 7 == 0) to = from + random_q(rng, 6, -0.01, 0.01);  // short moves: triangular / no cruise profiles
      MotionOptions mo;
      mo.profile = k % 2 ? MotionProfile::SCurve : MotionProfile::Trapezoid;
      mo.speed_scale = rng.uniform(0.1, 1);
      const SegmentTrajectory tr(r, from, to, mo);
      const double T = segment_time(r, from, to, mo).time_s;
      ASSERT_EQ(tr.duration_s(), T);
      const auto b = tr.phase_boundaries_s();
      ASSERT_GE(b.size(), 3u);
      EXPECT_EQ(b.front(), 0.0);
      EXPECT_EQ(b.back(), T);
      for (std::size_t i = 1; i < b.size(); ++i) EXPECT_GT(b[i], b[i - 1]);
      const JointState s0 = tr.at(0), s1 = tr.at(T), s_end = tr.at(T * (1 - 1e-12));
      EXPECT_LT((s0.q - from).cwiseAbs().maxCoeff(), 1e-15);
      EXPECT_EQ(s1.q, to);
      EXPECT_LT((s_end.q - to).cwiseAbs().maxCoeff(), 1e-9) << "the profile itself arrives, not only the clamp";
      EXPECT_LT(s0.qd.cwiseAbs().maxCoeff(), 1e-15);
      EXPECT_LT(s_end.qd.cwiseAbs().maxCoeff(), 1e-8);
      const double eps = 1e-9 * T;
      for (std::size_t i = 1; i + 1 < b.size(); ++i) {
        const JointState lo = tr.at(b[i] - eps), hi = tr.at(b[i] + eps);
        EXPECT_LT((lo.qd - hi.qd).cwiseAbs().maxCoeff(), 1e-6) << name << " " << k << " boundary " << i;
        if (mo.profile == MotionProfile::SCurve) {
          EXPECT_LT((lo.qdd - hi.qdd).cwiseAbs().maxCoeff(), 1e-5);
        }
      }
      // qd and qdd are the derivatives of q and qd; the slowest joint stays within its limits.
      const int sj = tr.slowest_joint();
      const JointSpec& js = r.joints[static_cast<std::size_t>(sj)];
      for (int n = 0; n < 20; ++n) {
        const double t = rng.uniform(0.01, 0.99) * T, h = 1e-6 * T;
        const JointState s = tr.at(t), p = tr.at(t + h), m = tr.at(t - h);
        EXPECT_LT(((p.q - m.q) / (2 * h) - s.qd).cwiseAbs().maxCoeff(), 1e-5);
        EXPECT_LT(((p.qd - m.qd) / (2 * h) - s.qdd).cwiseAbs().maxCoeff(), 1e-3);
        EXPECT_LE(std::abs(s.qd[sj]), js.max_velocity_rad_s * mo.speed_scale * (1 + 1e-9));
        EXPECT_LE(std::abs(s.qdd[sj]), js.max_acceleration_rad_s2 * (1 + 1e-9));
      }
    }
  }
}

TEST(SegmentTrajectory, NoMotionHasNoPhases) {
  const RobotModel r = load_robot("aubo_i5");
  const JointVector q = vec({0.1, 0.2, 0.3, 0.4, 0.5, 0.6});
  const SegmentTrajectory tr(r, q, q, {});
  EXPECT_EQ(tr.duration_s(), 0.0);
  EXPECT_TRUE(tr.phase_boundaries_s().empty());
  EXPECT_EQ(tr.at(1.0).q, q);
  EXPECT_EQ(DynamicsEnergyModel(r).move(q, q, {}).energy_j, 0.0);
}

// ---- the registry and the ma-proxy model -----------------------------------------------------------------------
TEST(EnergyModels, RegisteredByNameAndMaProxyIsTheWeightedRotation) {
  EXPECT_THAT(energy_model_names(), ::testing::ElementsAre("dynamics", "ma-proxy"));
  const RobotModel r = load_robot("rocr6");
  const auto proxy = make_energy_model("ma-proxy", r);
  const JointVector from = JointVector::Zero(6), to = vec({10, -20, 30, 0, 0, 40}) * (M_PI / 180);
  const MoveEnergy e = proxy->move(from, to, {});
  // Ma et al. 2023 Table 3 weights 0.200, 0.200, 0.118, 0.059, 0.059, 0.059.
  EXPECT_NEAR(e.weighted_rotation_deg, 0.2 * 10 + 0.2 * 20 + 0.118 * 30 + 0.059 * 40, 1e-9);
  EXPECT_EQ(e.energy_j, 0.0);
  EXPECT_EQ(e.duration_s, segment_time(r, from, to, {}).time_s);
  EXPECT_EQ(e.model, "ma-proxy");
  const auto dyn = make_energy_model("dynamics", r);
  EXPECT_STREQ(dyn->name(), "dynamics");
  EXPECT_GT(dyn->move(from, to, {}).energy_j, 0);
  try {
    make_energy_model("physics", r, {}, {"study.yaml", 3, "energy.model"});
    FAIL();
  } catch (const InputError& err) {
    EXPECT_EQ(err.where().key, "energy.model");
    EXPECT_THAT(err.what(), HasSubstr("dynamics, ma-proxy"));
  }
}

// ---- bad input -------------------------------------------------------------------------------------------------
TEST(Dynamics, MissingInertialNamesTheJointsLink) {
  const RobotModel r = load_robot("aubo_i5_zhang2024");  // no link data in that description
  try {
    Dynamics d(r);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "embedded:aubo_i5_zhang2024.yaml");
    EXPECT_EQ(e.where().key, "joints[0].link");
    EXPECT_THAT(e.what(), HasSubstr("shoulder_joint"));
    EXPECT_THAT(e.what(), HasSubstr("mass_kg"));
  }
  RobotModel one_missing = load_robot("aubo_i5");
  one_missing.joints[3].link.known = false;
  try {
    DynamicsEnergyModel m(one_missing);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().key, "joints[3].link");
    EXPECT_THAT(e.what(), HasSubstr("wrist1_joint"));
  }
}

TEST(Dynamics, ZeroGearRatioAndResistanceWithoutTorqueConstantAreInputErrors) {
  RobotModel r = pendulum(1, 0.5, true);
  r.joints[0].gear_ratio = 0;
  try {
    Dynamics d(r);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "pendulum.test");
    EXPECT_EQ(e.where().key, "joints[0].gear_ratio");
  }
  r.joints[0].gear_ratio = 100;
  r.joints[0].motor.winding_resistance_ohm = 0.4;  // K unknown
  try {
    DynamicsEnergyModel m(r);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().key, "joints[0].motor.torque_constant_nm_a");
    EXPECT_THAT(e.what(), HasSubstr("j1"));
  }
  EnergyOptions no_copper;
  no_copper.copper_loss = false;
  EXPECT_NO_THROW(DynamicsEnergyModel(r, no_copper));
  EnergyOptions bad;
  bad.quadrature_points = 9;
  EXPECT_THROW(validate(bad), InputError);
  EXPECT_THROW(DynamicsEnergyModel(load_robot("aubo_i5")).hold(JointVector::Zero(6), -1), InputError);
}

}  // namespace
}  // namespace pickopt::energy
