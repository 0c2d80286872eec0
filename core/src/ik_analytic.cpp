// Closed-form IK of the AUBO-i5 / UR family (Zhang et al. 2024, section 2.1.2, eqs. 3-23), derived from the
// chain's own modified D-H parameters with every sign kept, so it serves any arm of that pattern:
//   joint 1 vertical; joint 2 perpendicular to it (alpha1 = +-90 deg); joints 2, 3, 4 parallel (alpha2, alpha3
//   in {0, 180 deg}); joints 5 and 6 perpendicular (alpha4, alpha5 = +-90 deg) with a4 = a5 = 0.
// The pre transform of joint 1 is folded into the base and the post transform of joint 6 into the tool, so the
// wrist centre (axes 5 and 6 meet there) is the origin of the frame right after the joint-6 rotation.
// Steps: q1 from the shoulder-offset plane through the wrist centre (eqs. 7-9), q5 and q6 from the direction of
// the joint-2 axis seen in the wrist frame (eqs. 10-13), then a planar 3R arm for q2, q3, q4 (eqs. 15-23; with
// alpha2 = alpha3 = 180 deg the planar angles are q2, -q3, q4, hence Zhang's q2 - q3 + q4).
// Branch order: q1 (+, - half chord), then sin(q5) >= 0 before < 0, then elbow +/-.
// Every candidate is checked by FK, to opt.tolerance in metres and in |R - R_d|_F: the chain product
// M1(q1) Mid(q2, q3, q4) S(q5, q6, tool) of the joints' own transforms must equal the target T, checked as
// Mid == G = M1^-1 T S^-1 (exactly equivalent; M1, S and G are shared by the branches), on the cos/sin pairs
// whose atan2 are the returned angles. A failing candidate gets a few Gauss-Newton steps on the model's fk()
// and jacobian() and is dropped if it still fails.
// Speed (bench/bench_kinematics.cpp, AnalyticIk prepared once per robot): 0.64-0.91 us for all branches of a
// pose. The angles are taken in one batch per pose (atan2_batch); no heap allocation besides the returned
// vector on the regular path.
#include <fmt/format.h>

#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "pickopt/core/angles.hpp"
#include "pickopt/core/errors.hpp"
#include "pickopt/core/ik.hpp"

namespace pickopt {
namespace {

constexpr double kTwoPi = 2 * M_PI;
constexpr double kStructureTol = 1e-12;  // chain entries that must be 0 or +-1 for the closed form
constexpr double kMergeSin = 1e-7;       // |sin| below which two elbow (or shoulder) branches are one
constexpr double kAxisEps = 1e-10;       // m: a point this close to an axis lies on it (free joint)
constexpr double kDuplicateTolRad = 1e-9;
constexpr int kNewtonSteps = 6;
constexpr int kShoulderGridFactor = 32;  // q1 grid (x singular_samples) searched when q1 is free

struct CosSin {
  double c = 1, s = 0;
};
CosSin unit(double c, double s) {
  const double inv = 1 / std::sqrt(c * c + s * s);
  return {c * inv, s * inv};
}
CosSin minus(CosSin a, CosSin b) { return {a.c * b.c + a.s * b.s, a.s * b.c - a.c * b.s}; }  // angle a - b
CosSin of_angle(double t) { return {std::cos(t), std::sin(t)}; }

[[gnu::always_inline]] inline double wrap_pi(double x) {  // into (-pi, pi]; the common cases without a division
  if (x > -M_PI && x <= M_PI) return x;
  if (x > M_PI && x <= 3 * M_PI) return x - kTwoPi;
  if (x <= -M_PI && x > -3 * M_PI) return x + kTwoPi;
  double y = std::remainder(x, kTwoPi);
  if (y <= -M_PI) y += kTwoPi;
  return y;
}

/// One joint: pre = Rx(alpha) Tx(a), rotation about z, post = Tz(d) (Zhang eq. 1).
struct Link {
  double ca = 1, sa = 0, a = 0, d = 0;
};

/// m = Rz(t) m and m = Rx(alpha) m, applied to rotation and translation (Rx, Rz with a known cos/sin).
void rotate_z_left(Eigen::Isometry3d& m, CosSin t) {
  for (int c = 0; c < 4; ++c) {
    const double x = m.matrix()(0, c), y = m.matrix()(1, c);
    m.matrix()(0, c) = t.c * x - t.s * y;
    m.matrix()(1, c) = t.s * x + t.c * y;
  }
}
void rotate_x_left(Eigen::Isometry3d& m, double ca, double sa) {
  for (int c = 0; c < 4; ++c) {
    const double y = m.matrix()(1, c), z = m.matrix()(2, c);
    m.matrix()(1, c) = ca * y - sa * z;
    m.matrix()(2, c) = sa * y + ca * z;
  }
}
/// r = r Rz(t) and r = r Rx(alpha): column operations.
[[gnu::always_inline]] inline void rotate_z_right(Eigen::Matrix3d& r, CosSin t) {
  const Eigen::Vector3d c0 = r.col(0), c1 = r.col(1);
  r.col(0) = t.c * c0 + t.s * c1;
  r.col(1) = t.c * c1 - t.s * c0;
}
[[gnu::always_inline]] inline void rotate_x_right(Eigen::Matrix3d& r, double ca, double sa) {
  const Eigen::Vector3d c1 = r.col(1), c2 = r.col(2);
  r.col(1) = ca * c1 + sa * c2;
  r.col(2) = ca * c2 - sa * c1;
}

bool is_identity(const Eigen::Isometry3d& m) {  // exactly; the translation first (a D-H post Tz(d) fails at once)
  const auto& a = m.matrix();
  if (a(2, 3) != 0 || a(0, 3) != 0 || a(1, 3) != 0) return false;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      if (a(r, c) != (r == c ? 1.0 : 0.0)) return false;
  return true;
}
/// a * b, skipping the product when one of them is the identity (the usual base, tool and first pre).
Eigen::Isometry3d compose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  if (is_identity(a)) return b;
  if (is_identity(b)) return a;
  return a * b;
}

/// The closed-form parameters of one robot, read from its chain (what fk() uses).
struct Arm {
  std::array<Link, 6> link;        // link[0].ca/sa/a unused (joint 1's pre is in base_inv); link[5].d = 0
  std::array<double, 6> offset{};  // theta_i = q_i + offset_i
  double s1 = 1, c2 = 1, c23 = 1, s4 = 1, s5 = 1;  // sin(alpha1), cos(alpha2), cos(alpha2 + alpha3), ...
  double plane_offset = 0;  // distance of the arm plane from joint 1 along the joint-2 axis: d2 + c2 d3 + c23 d4
  double max_reach = 0;     // upper bound of |wrist centre - shoulder|
  bool plain_base = false, plain_tool = false;  // base * pre_1, post_6 * tool are the identity
  Eigen::Isometry3d base_inv;                   // (base * pre_1)^-1, set unless plain_base
  Eigen::Isometry3d tool;                       // post_6 * tool
  Eigen::Isometry3d tool_inv;                   // set unless plain_tool
};

bool near(double v, double target) { return std::abs(v - target) <= kStructureTol; }
double unit_sign(double v) { return v >= 0 ? 1.0 : -1.0; }

[[noreturn]] void not_this_family(const RobotModel& robot, const std::string& what) {
  throw InfeasibleError("ik_analytic: robot '" + robot.name +
                        "' does not have the AUBO/UR pattern the closed form needs: " + what + " (use ik_numeric)");
}

Arm read_arm(const RobotModel& robot) {
  if (robot.dof() != 6) not_this_family(robot, std::to_string(robot.dof()) + " joints, not 6");
  Arm arm;
  for (std::size_t i = 0; i < 6; ++i) {
    const ChainJoint& j = robot.chain[i];
    auto name = [i] { return "joint " + std::to_string(i + 1); };
    // Sums of |deviation| from the required 0 / 1 entries: one comparison per requirement.
    if (std::abs(j.axis.x()) + std::abs(j.axis.y()) + std::abs(j.axis.z() - 1) > kStructureTol)
      not_this_family(robot, name() + " does not turn about its z axis");
    const auto& pre = j.pre.matrix();
    if (i > 0 && std::abs(pre(0, 0) - 1) + std::abs(pre(0, 1)) + std::abs(pre(0, 2)) + std::abs(pre(1, 0)) +
                         std::abs(pre(2, 0)) + std::abs(pre(1, 3)) + std::abs(pre(2, 3)) >
                     kStructureTol)
      not_this_family(robot, name() + ": the transform before the joint is not Rx(alpha) Tx(a) (modified D-H)");
    const auto& post = j.post.matrix();
    if (i < 5 && (post.topLeftCorner<3, 3>() - Eigen::Matrix3d::Identity()).cwiseAbs().sum() + std::abs(post(0, 3)) +
                         std::abs(post(1, 3)) >
                     kStructureTol)
      not_this_family(robot, name() + ": the transform after the joint is not Tz(d) (modified D-H)");
    arm.link[i] = Link{pre(1, 1), pre(2, 1), pre(0, 3), i < 5 ? post(2, 3) : 0.0};
    arm.offset[i] = j.offset_rad;
  }
  const auto& l = arm.link;
  if (!near(std::abs(l[1].sa), 1)) not_this_family(robot, "joint 2 is not perpendicular to joint 1");
  if (!near(std::abs(l[2].ca), 1) || !near(std::abs(l[3].ca), 1))
    not_this_family(robot, "joints 2, 3, 4 are not parallel");
  if (!near(std::abs(l[4].sa), 1) || !near(std::abs(l[5].sa), 1))
    not_this_family(robot, "joints 4, 5, 6 are not mutually perpendicular");
  if (!near(l[4].a, 0) || !near(l[5].a, 0)) not_this_family(robot, "axes 5 and 6 do not meet (a4, a5 must be 0)");
  if (std::abs(l[2].a) <= kStructureTol || std::abs(l[3].a) <= kStructureTol)
    not_this_family(robot, "a2 or a3 is zero");
  arm.s1 = unit_sign(l[1].sa);
  arm.c2 = unit_sign(l[2].ca);
  arm.c23 = arm.c2 * unit_sign(l[3].ca);
  arm.s4 = unit_sign(l[4].sa);
  arm.s5 = unit_sign(l[5].sa);
  arm.plane_offset = l[1].d + arm.c2 * l[2].d + arm.c23 * l[3].d;
  const double in_plane = std::abs(l[1].a) + std::abs(l[2].a) + std::abs(l[3].a) + std::abs(l[4].d);
  arm.max_reach = std::sqrt(arm.plane_offset * arm.plane_offset + in_plane * in_plane);
  arm.plain_base = is_identity(robot.base) && is_identity(robot.chain[0].pre);
  if (!arm.plain_base) arm.base_inv = compose(robot.base, robot.chain[0].pre).inverse(Eigen::Isometry);
  arm.tool = compose(robot.chain[5].post, robot.tool);
  arm.plain_tool = is_identity(arm.tool);
  if (!arm.plain_tool) arm.tool_inv = arm.tool.inverse(Eigen::Isometry);
  return arm;
}

/// One candidate: theta_i = q_i + offset_i as cos/sin pairs, and its squared FK error. The angles are taken
/// in batches (atan2_batch) when the candidates are finalised.
struct Candidate {
  std::array<CosSin, 6> cs;
  double err2;
};
constexpr std::size_t kBatch = 8;  // candidates per batch: all eight branches of a regular pose

/// Per q1 branch: theta1 and M1^-1 F6 with M1 = Rz(theta1) Tz(d1) Rx(alpha1) Tx(a1): the wrist frame seen
/// from joint 2 before its rotation (eq. 3).
struct ShoulderBranch {
  CosSin t1;
  Eigen::Isometry3d m1_wrist;
};

/// Per wrist branch: theta5, theta6, and G = M1^-1 T S^-1 with S = step5 step6 tool, which the joints 2-4
/// must reproduce; sp = S's translation (the tool point seen from the frame of joint 4) for the FK check.
struct WristBranch {
  CosSin t5, t6;
  Eigen::Isometry3d g;
  Eigen::Vector3d sp;
};

/// What made a pose fail or singular, for IkResult::reason.
struct Notes {
  bool shoulder_free = false, shoulder_merged = false, wrist_free = false, elbow_merged = false, elbow_free = false;
  double elbow_distance_m = 0;  // joint-4 axis from joint-2 axis on the failing branch nearest the reachable span
  double elbow_excess_m = INFINITY;
  int verify_failures = 0;
  double best_failed_error = INFINITY;
  void elbow_failure(double distance, double excess) {
    if (excess < elbow_excess_m) {
      elbow_excess_m = excess;
      elbow_distance_m = distance;
    }
  }
};

struct Arc {
  double start, length;
};

/// The angles t where mid + amp cos(t - mu) lies in [lo^2, hi^2], as arcs (none, one or two).
std::vector<Arc> closing_arcs(double mid, double amp, double mu, double lo, double hi) {
  if (amp <= 1e-15) {
    if (mid >= lo * lo && mid <= hi * hi) return {{0, kTwoPi}};
    return {};
  }
  const double u = (hi * hi - mid) / amp, l = (lo * lo - mid) / amp;
  if (l > 1 || u < -1) return {};
  const double a = std::acos(std::min(u, 1.0)), b = std::acos(std::max(l, -1.0));  // cos(delta) in [l, u]
  if (a <= 0 && b >= M_PI) return {{0, kTwoPi}};
  if (a <= 0) return {{mu - b, 2 * b}};
  if (b >= M_PI) return {{mu + a, kTwoPi - 2 * a}};
  return {{mu + a, b - a}, {mu - b, b - a}};
}

/// The frame after the joint-6 rotation for a tool pose: (base pre_1)^-1 pose (post_6 tool)^-1.
Eigen::Isometry3d wrist_frame(const Arm& arm, const Eigen::Isometry3d& pose) {
  if (arm.plain_base) return arm.plain_tool ? pose : pose * arm.tool_inv;
  return arm.plain_tool ? arm.base_inv * pose : arm.base_inv * pose * arm.tool_inv;
}

class Solver {
 public:
  Solver(const RobotModel& robot, const Arm& arm, const Eigen::Isometry3d& pose, const IkOptions& opt)
      : robot_(robot), arm_(arm), pose_(pose), opt_(opt), wrist_(wrist_frame(arm, pose)) {
    result_.solutions.reserve(8);
  }

  IkResult run();

 private:
  void solve_theta1(CosSin t1);
  WristBranch wrist_branch(const ShoulderBranch& sh, CosSin t5, CosSin t6) const;
  void solve_wrist_family(const ShoulderBranch& sh, CosSin t5);
  void solve_elbow(const ShoulderBranch& sh, const WristBranch& wr);
  void emit(const Candidate& c);
  void flush();
  void finalise(JointVector&& q, double err2);
  bool newton_refine(JointVector& q) const;
  void add_solution(JointVector&& q);
  std::string unreachable_reason(double wrist_distance) const;
  std::string singular_reason() const;
  void apply_limits();

  const RobotModel& robot_;
  const Arm& arm_;
  const Eigen::Isometry3d& pose_;
  const IkOptions& opt_;
  const Eigen::Isometry3d wrist_;                // frame after the joint-6 rotation; its origin is the wrist centre
  std::vector<JointVector>* collect_ = nullptr;  // when set, verified solutions are gathered here
  std::array<Candidate, kBatch> pending_;        // candidates waiting for their angles, in branch order
  std::size_t n_pending_ = 0;
  Notes notes_;
  IkResult result_;
};

IkResult Solver::run() {
  const Eigen::Vector3d w = wrist_.translation();
  const double wrist_distance = (w - Eigen::Vector3d(0, 0, arm_.link[0].d)).norm();
  if (wrist_distance > arm_.max_reach + opt_.tolerance) {
    result_.reason = unreachable_reason(wrist_distance);
    return std::move(result_);
  }
  // theta1: the wrist centre lies in the arm plane, n(theta1) . w = plane_offset (eqs. 7-9), n = joint-2 axis.
  const double rho2 = w.x() * w.x() + w.y() * w.y();
  const double rho = std::sqrt(rho2);
  const double dp = -arm_.s1 * arm_.plane_offset;  // w_y cos(theta1) - w_x sin(theta1) = dp
  if (rho <= kAxisEps && std::abs(dp) <= kAxisEps) {
    // Shoulder singular: the wrist centre is on the joint-1 axis and the arm plane contains it, so q1 is free.
    // Samples: of a grid of q1 = 2 pi k / (32 N), those giving solutions, N of them spread evenly.
    notes_.shoulder_free = true;
    const int n = opt_.singular_samples, grid = kShoulderGridFactor * n;
    std::vector<std::vector<JointVector>> found(static_cast<std::size_t>(grid));
    std::vector<int> feasible;
    for (int k = 0; k < grid; ++k) {
      collect_ = &found[static_cast<std::size_t>(k)];
      solve_theta1(of_angle(kTwoPi * k / grid + arm_.offset[0]));
      flush();
      if (!collect_->empty()) feasible.push_back(k);
    }
    collect_ = nullptr;
    const auto f = static_cast<int>(feasible.size());
    for (int j = 0; j < std::min(n, f); ++j)
      for (JointVector& q : found[static_cast<std::size_t>(feasible[static_cast<std::size_t>(f <= n ? j : j * f / n)])])
        add_solution(std::move(q));
  } else if (rho < std::abs(dp) - opt_.tolerance) {
    result_.reason = fmt::format(
        "unreachable: no q1: the wrist centre is {:.4f} m from the joint-1 axis, inside the {:.4f} m shoulder-offset "
        "cylinder",
        rho, std::abs(dp));
    return std::move(result_);
  } else {
    double h = std::sqrt(std::max(0.0, rho2 - dp * dp));
    if (h <= kMergeSin * rho) {
      h = 0;
      notes_.shoulder_merged = true;
    }
    for (double sigma : {1.0, -1.0}) {
      // theta1 = atan2(w_y, w_x) - atan2(dp, sigma h), as cos/sin without trigonometry.
      const CosSin t1 = unit(w.x() * sigma * h + w.y() * dp, w.y() * sigma * h - w.x() * dp);
      solve_theta1(t1);
      if (h == 0) break;
    }
    flush();
  }
  if (opt_.within_limits) apply_limits();
  if (!result_.solutions.empty()) {
    result_.singular =
        notes_.shoulder_free || notes_.shoulder_merged || notes_.wrist_free || notes_.elbow_merged || notes_.elbow_free;
    if (result_.reason.empty()) result_.reason = result_.singular ? singular_reason() : "ok";
  } else if (result_.reason.empty()) {
    result_.reason = unreachable_reason(wrist_distance);
  }
  return std::move(result_);
}

void Solver::solve_theta1(CosSin t1) {
  // M1^-1 F6 = Tx(-a1) Rx(-alpha1) Tz(-d1) Rz(-theta1) F6 (eq. 3).
  ShoulderBranch sh{t1, wrist_};
  rotate_z_left(sh.m1_wrist, CosSin{t1.c, -t1.s});
  sh.m1_wrist(2, 3) -= arm_.link[0].d;
  rotate_x_left(sh.m1_wrist, arm_.link[1].ca, -arm_.link[1].sa);
  sh.m1_wrist(0, 3) -= arm_.link[1].a;
  // n = joint-2 axis in the frame of joint 1 = Rz(theta1) Rx(alpha1) e_z; the joint-4 axis is c23 n.
  const Eigen::Vector3d n(arm_.s1 * t1.s, -arm_.s1 * t1.c, 0);
  const Eigen::Vector3d nw = wrist_.linear().transpose() * n;  // n in the wrist frame: (x6.n, y6.n, z6.n)
  const double s4 = arm_.s4 * arm_.c23;
  // n_6 = s4 (sin t5 cos t6, -sin t5 sin t6, -s5 cos t5)   (eqs. 6, 10-13 for the AUBO signs)
  const double c5 = -s4 * arm_.s5 * nw.z();
  const double s5abs = std::sqrt(nw.x() * nw.x() + nw.y() * nw.y());  // |sin theta5|, accurate where cos ~ +-1
  if (s5abs <= 0.1 * opt_.tolerance) {
    notes_.wrist_free = true;
    solve_wrist_family(sh, CosSin{c5 >= 0 ? 1.0 : -1.0, 0.0});
    return;
  }
  const CosSin t5 = unit(c5, s5abs), t6 = unit(s4 * nw.x(), -s4 * nw.y());
  solve_elbow(sh, wrist_branch(sh, t5, t6));
  // The flipped wrist: sin theta5 < 0, theta6 + pi.
  solve_elbow(sh, wrist_branch(sh, CosSin{t5.c, -t5.s}, CosSin{-t6.c, -t6.s}));
}

WristBranch Solver::wrist_branch(const ShoulderBranch& sh, CosSin t5, CosSin t6) const {
  // With a4 = a5 = 0: step5 = Rx(alpha4) Rz(theta5) Tz(d5), step6 = Rx(alpha5) Rz(theta6), S = step5 step6 tool.
  // G = M1^-1 F6 step6^-1 step5^-1 = M1^-1 F6 Rz(-theta6) Rx(-alpha5) Tz(-d5) Rz(-theta5) Rx(-alpha4).
  const Link& l5 = arm_.link[4];
  const Link& l6 = arm_.link[5];
  WristBranch w{t5, t6, sh.m1_wrist, Eigen::Vector3d::Zero()};
  Eigen::Matrix3d r = sh.m1_wrist.linear();
  rotate_z_right(r, CosSin{t6.c, -t6.s});
  rotate_x_right(r, l6.ca, -l6.sa);
  w.g.translation() -= l5.d * r.col(2);
  rotate_z_right(r, CosSin{t5.c, -t5.s});
  rotate_x_right(r, l5.ca, -l5.sa);
  w.g.linear() = r;
  // sp = S's translation = Rx(alpha4) (Rz(theta5) Rx(alpha5) Rz(theta6) p_tool + d5 e_z).
  const Eigen::Vector3d& pt = arm_.tool.translation();
  Eigen::Vector3d v(t6.c * pt.x() - t6.s * pt.y(), t6.s * pt.x() + t6.c * pt.y(), pt.z());
  v = Eigen::Vector3d(v.x(), l6.ca * v.y() - l6.sa * v.z(), l6.sa * v.y() + l6.ca * v.z());
  v = Eigen::Vector3d(t5.c * v.x() - t5.s * v.y(), t5.s * v.x() + t5.c * v.y(), v.z() + l5.d);
  w.sp = Eigen::Vector3d(v.x(), l5.ca * v.y() - l5.sa * v.z(), l5.sa * v.y() + l5.ca * v.z());
  return w;
}

void Solver::solve_wrist_family(const ShoulderBranch& sh, CosSin t5) {
  // Axes 4 and 6 are parallel: theta4 and theta6 move together and theta6 is a free parameter. As theta6 turns,
  // the joint-4 axis circles the wrist centre in the arm plane, so its squared distance from the joint-2 axis is
  // mid + amp cos(theta6 - mu): the elbow closes on an interval (or two) of theta6, found exactly here.
  // Samples: q6 = 2 pi k / N when the whole circle closes, else N points evenly spread over the closing arcs
  // (centres of N equal parts, so no sample sits on a stretched-elbow end); a family that only touches the
  // reachable span (arcs shorter than 1e-6 rad) is the single configuration at the touching point.
  auto dist2 = [&](CosSin t6) {
    const WristBranch wb = wrist_branch(sh, t5, t6);
    const Eigen::Isometry3d& g = wb.g;
    const Eigen::Vector3d t = g.translation() - arm_.c23 * arm_.plane_offset * g.linear().col(2);
    return t.x() * t.x() + t.y() * t.y();
  };
  const double f0 = dist2({1, 0}), f1 = dist2({0, 1}), f2 = dist2({-1, 0});
  const double mid = 0.5 * (f0 + f2), qc = 0.5 * (f0 - f2), qs = f1 - mid;
  const double amp = std::sqrt(qc * qc + qs * qs), mu = std::atan2(qs, qc);
  const double la = std::abs(arm_.link[2].a), lb = std::abs(arm_.link[3].a);
  const int n = opt_.singular_samples;
  std::vector<double> thetas;
  const std::vector<Arc> exact = closing_arcs(mid, amp, mu, std::abs(la - lb), la + lb);
  double total = 0;
  for (const Arc& a : exact) total += a.length;
  if (exact.size() == 1 && exact[0].length >= kTwoPi) {
    for (int k = 0; k < n; ++k) thetas.push_back(kTwoPi * k / n + arm_.offset[5]);
  } else if (total >= 1e-6) {
    for (int k = 0; k < n; ++k) {
      double t = (k + 0.5) * total / n;
      for (const Arc& a : exact) {
        if (t <= a.length) {
          thetas.push_back(a.start + t);
          break;
        }
        t -= a.length;
      }
    }
  } else {
    const std::vector<Arc> slack =
        closing_arcs(mid, amp, mu, std::max(0.0, std::abs(la - lb) - opt_.tolerance), la + lb + opt_.tolerance);
    if (!slack.empty()) {
      thetas.push_back(slack[0].start + 0.5 * slack[0].length);
    } else {
      const double far = std::sqrt(mid + amp), close = std::sqrt(std::max(0.0, mid - amp));
      const bool beyond = close > la + lb;  // else the whole circle is inside the folded span
      notes_.elbow_failure(beyond ? close : far, beyond ? close - (la + lb) : std::abs(la - lb) - far);
    }
  }
  for (double th : thetas) solve_elbow(sh, wrist_branch(sh, t5, of_angle(th)));
}

void Solver::solve_elbow(const ShoulderBranch& sh, const WristBranch& wr) {
  // G = Planar(phi2, phi3, phi4) Tz(plane_offset) Rx(alpha2 + alpha3): undo the last two (eqs. 16-18).
  const Eigen::Vector3d t = wr.g.translation() - arm_.c23 * arm_.plane_offset * wr.g.linear().col(2);
  const double x = t.x(), y = t.y();
  const CosSin sum = unit(wr.g.linear()(0, 0), wr.g.linear()(1, 0));  // phi2 + phi3 + phi4 (eq. 15)
  const double a2 = arm_.link[2].a, a3 = arm_.link[3].a;
  const double r2 = x * x + y * y, r = std::sqrt(r2);
  const double hi = std::abs(a2) + std::abs(a3), lo = std::abs(std::abs(a2) - std::abs(a3));
  if (r > hi + opt_.tolerance || r < lo - opt_.tolerance) {
    notes_.elbow_failure(r, r > hi ? r - hi : lo - r);
    return;
  }
  // Law of cosines for the elbow (eqs. 19-22), clamped at a stretched or folded arm.
  double c3 = std::clamp((r2 - a2 * a2 - a3 * a3) / (2 * a2 * a3), -1.0, 1.0);
  double s3 = std::sqrt(1 - c3 * c3);
  if (s3 <= kMergeSin) {
    s3 = 0;
    c3 = c3 >= 0 ? 1.0 : -1.0;
    notes_.elbow_merged = true;
  }
  const bool phi2_free = r <= kAxisEps;  // folded with |a2| = |a3|: the wrist is on the joint-2 axis
  if (phi2_free) notes_.elbow_free = true;
  const int samples = phi2_free ? opt_.singular_samples : 1;
  const CosSin towards = phi2_free ? CosSin{} : unit(x, y);
  const double ex = a2 + a3 * c3, ey = a3 * s3, inv_e = 1 / std::sqrt(ex * ex + ey * ey);  // elbow-to-wrist direction
  // The FK check, factorised. Mid = Planar(phi2, phi3, phi4) Tz(plane_offset) Rx(alpha2 + alpha3) (eq. 1 with
  // alpha2, alpha3 in {0, 180 deg}) has the rotation Rz(phi2 + phi3 + phi4) diag(1, c23, c23) = Rz(sum)
  // diag(1, c23, c23), the same for every candidate of this wrist branch, and the translation
  // (a2 e(phi2) + a3 e(phi2 + phi3), plane_offset). T - T_target = M1 (Mid - G) S, so |dR|_F = |R_Mid - R_G|_F
  // and dp = dR sp + p_Mid - p_G: only the planar part of dp differs between the candidates.
  const double c23 = arm_.c23;
  Eigen::Matrix3d dr;
  dr << sum.c, -c23 * sum.s, 0, sum.s, c23 * sum.c, 0, 0, 0, c23;
  dr -= wr.g.linear();
  const double err_r = dr.squaredNorm();
  const Eigen::Vector3d dp_branch = dr * wr.sp + Eigen::Vector3d(0, 0, arm_.plane_offset) - wr.g.translation();
  for (double kappa : {1.0, -1.0}) {
    const CosSin phi3{c3, kappa * s3};
    for (int k = 0; k < samples; ++k) {
      // phi2 = atan2(y, x) - atan2(a3 sin phi3, a2 + a3 cos phi3); free (sampled at 2 pi k / N) when r = 0.
      const CosSin phi2 = phi2_free ? of_angle(kTwoPi * k / samples + arm_.offset[1])
                                    : minus(towards, CosSin{ex * inv_e, kappa * ey * inv_e});
      const CosSin phi4 = minus(minus(sum, phi2), phi3);  // eq. 23
      const CosSin phi23{phi2.c * phi3.c - phi2.s * phi3.s, phi2.s * phi3.c + phi2.c * phi3.s};
      const double px = dp_branch.x() + a2 * phi2.c + a3 * phi23.c, py = dp_branch.y() + a2 * phi2.s + a3 * phi23.s;
      // Planar angles to joint angles: theta3 = c2 phi3, theta4 = c23 phi4 (Zhang: q2 - q3 + q4).
      emit({{sh.t1, phi2, CosSin{phi3.c, arm_.c2 * phi3.s}, CosSin{phi4.c, c23 * phi4.s}, wr.t5, wr.t6},
            std::max(err_r, px * px + py * py + dp_branch.z() * dp_branch.z())});
    }
    if (s3 == 0) break;
  }
}

bool Solver::newton_refine(JointVector& q) const {
  // Gauss-Newton on the model's own FK, pseudo-inverse so that a singular Jacobian does not blow up.
  auto close_enough = [&](const Eigen::Isometry3d& t) {
    return (t.translation() - pose_.translation()).norm() <= opt_.tolerance &&
           (t.linear() - pose_.linear()).norm() <= opt_.tolerance;
  };
  for (int it = 0; it < kNewtonSteps; ++it) {
    const Eigen::Isometry3d t = fk(robot_, q);
    if (close_enough(t)) return true;
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = pose_.translation() - t.translation();
    const Eigen::AngleAxisd aa(Eigen::Quaterniond(pose_.linear() * t.linear().transpose()).normalized());
    e.tail<3>() = aa.angle() * aa.axis();
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(jacobian(robot_, q)),
                                          Eigen::ComputeThinU | Eigen::ComputeThinV);
    svd.setThreshold(1e-10);
    q += svd.solve(Eigen::VectorXd(e));
  }
  return close_enough(fk(robot_, q));
}

void Solver::emit(const Candidate& c) {
  pending_[n_pending_++] = c;
  if (n_pending_ == kBatch) flush();
}

void Solver::flush() {
  // The angles of all pending candidates in one batch, then each is finalised in branch order.
  const std::size_t n = 6 * n_pending_;
  std::array<double, 6 * kBatch> sines, cosines, angles;
  for (std::size_t k = 0; k < n_pending_; ++k)
    for (std::size_t i = 0; i < 6; ++i) {
      sines[6 * k + i] = pending_[k].cs[i].s;
      cosines[6 * k + i] = pending_[k].cs[i].c;
    }
  atan2_batch({sines.data(), n}, {cosines.data(), n}, {angles.data(), n});
  for (std::size_t k = 0; k < n_pending_; ++k) {
    JointVector q(6);
    for (std::size_t i = 0; i < 6; ++i) q[static_cast<Eigen::Index>(i)] = wrap_pi(angles[6 * k + i] - arm_.offset[i]);
    finalise(std::move(q), pending_[k].err2);
  }
  n_pending_ = 0;
}

void Solver::finalise(JointVector&& q, double err2) {
  if (!(err2 <= opt_.tolerance * opt_.tolerance)) {
    const double err = std::sqrt(err2);
    if (!std::isfinite(err) || !q.allFinite() || !newton_refine(q)) {
      ++notes_.verify_failures;
      notes_.best_failed_error = std::min(notes_.best_failed_error, err);
      return;
    }
    for (Eigen::Index i = 0; i < 6; ++i) q[i] = wrap_pi(q[i]);
  }
  if (collect_)
    collect_->push_back(std::move(q));
  else
    add_solution(std::move(q));
}

void Solver::add_solution(JointVector&& q) {
  // Both in (-pi, pi]: the same angle iff the difference is ~0 or ~+-2 pi. Joints 3, 5, 1 first: they tell
  // the elbow, wrist and shoulder branches apart, so distinct solutions usually differ at the first test.
  static constexpr std::array<Eigen::Index, 6> order{2, 4, 0, 1, 3, 5};
  for (const JointVector& s : result_.solutions) {
    bool same = true;
    for (std::size_t k = 0; k < 6 && same; ++k) {
      const double d = std::abs(s[order[k]] - q[order[k]]);
      same = d <= kDuplicateTolRad || d >= kTwoPi - kDuplicateTolRad;
    }
    if (same) return;
  }
  result_.solutions.push_back(std::move(q));
}

void Solver::apply_limits() {
  const std::size_t before = result_.solutions.size();
  result_.solutions = turn_copies_within_limits(robot_, result_.solutions);
  if (result_.solutions.empty() && before > 0)
    result_.reason = fmt::format("no solution within the joint limits ({} analytic solutions, all outside)", before);
}

std::string Solver::unreachable_reason(double wrist_distance) const {
  if (wrist_distance > arm_.max_reach + opt_.tolerance)
    return fmt::format("unreachable: wrist centre {:.4f} m from the shoulder, the arm reaches {:.4f} m", wrist_distance,
                       arm_.max_reach);
  if (notes_.verify_failures > 0)
    return fmt::format("no branch reproduced the pose to {:g} (closest {:.3g}); {} candidates rejected", opt_.tolerance,
                       notes_.best_failed_error, notes_.verify_failures);
  const double la = std::abs(arm_.link[2].a), lb = std::abs(arm_.link[3].a);
  return fmt::format(
      "unreachable: the elbow cannot close on any branch: the joint-4 axis would be {:.4f} m from the joint-2 axis, "
      "upper arm and forearm span {:.4f}..{:.4f} m",
      notes_.elbow_distance_m, std::abs(la - lb), la + lb);
}

std::string Solver::singular_reason() const {
  std::vector<std::string> parts;
  const int n = opt_.singular_samples;
  if (notes_.shoulder_free)
    parts.push_back(fmt::format("shoulder singular: wrist centre on the joint-1 axis, q1 is free ({} samples)", n));
  if (notes_.shoulder_merged)
    parts.push_back("shoulder singular: wrist centre on the shoulder-offset cylinder, the two q1 branches coincide");
  if (notes_.wrist_free)
    parts.push_back(fmt::format(
        "wrist singular (sin q5 = 0): axes 4 and 6 are parallel, a one-parameter family in q4 and q6 sampled at {} "
        "values of q6 per arm branch",
        n));
  if (notes_.elbow_merged)
    parts.push_back("elbow singular (arm fully stretched or folded): the elbow branches coincide");
  if (notes_.elbow_free) parts.push_back(fmt::format("elbow folded onto the joint-2 axis: q2 is free ({} samples)", n));
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : "; ") + p;
  return out;
}

}  // namespace

struct AnalyticIk::Prepared {
  RobotModel robot;
  Arm arm;
};

namespace {
void require_closed_form(const RobotModel& robot) {
  if (!robot.analytic_ik)
    throw InfeasibleError("ik_analytic: robot '" + robot.name +
                          "' has no closed-form IK (analytic_ik: false); use ik_numeric");
}
void check_request(const Eigen::Isometry3d& pose, const IkOptions& opt) {
  if (!(opt.tolerance > 0) || !std::isfinite(opt.tolerance))
    throw InputError({"option", 0, "tolerance"}, std::to_string(opt.tolerance), "IK tolerance must be positive",
                     "> 0 (m and rad)");
  if (opt.singular_samples < 1 || opt.singular_samples > 4096)
    throw InputError({"option", 0, "singular_samples"}, std::to_string(opt.singular_samples),
                     "number of samples of a singular family out of range", "1..4096");
  if (!pose.matrix().allFinite())
    throw InputError({"option", 0, "pose"}, "", "target pose is not finite", "a finite pose");
}
}  // namespace

AnalyticIk::AnalyticIk(const RobotModel& robot) {
  require_closed_form(robot);
  prepared_ = std::make_shared<const Prepared>(Prepared{robot, read_arm(robot)});
}

const RobotModel& AnalyticIk::robot() const { return prepared_->robot; }

IkResult AnalyticIk::solve(const Eigen::Isometry3d& pose, const IkOptions& opt) const {
  check_request(pose, opt);
  return Solver(prepared_->robot, prepared_->arm, pose, opt).run();
}

IkResult ik_analytic(const RobotModel& robot, const Eigen::Isometry3d& pose, const IkOptions& opt) {
  require_closed_form(robot);  // as AnalyticIk(robot).solve(pose, opt), without copying the robot
  check_request(pose, opt);
  const Arm arm = read_arm(robot);
  return Solver(robot, arm, pose, opt).run();
}

}  // namespace pickopt
