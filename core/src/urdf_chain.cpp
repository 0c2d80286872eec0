// URDF import: the serial chain between two links of a URDF (urdfdom) as a RobotModel.
// Conventions chosen here (see load_urdf_chain in robot_io.hpp):
// - a revolute/continuous joint becomes ChainJoint{pre = (fixed transforms since the previous movable
//   joint) * joint origin, axis = URDF axis (normalised), offset = 0, post = identity};
// - fixed joints after the last movable joint go into that joint's `post`, so fk(robot, q, false) is the
//   pose of tip_link and `tool` stays identity for the user's tool;
// - continuous joints get the limits [-2 pi, 2 pi] (one full turn each way, the range the AUBO URDF uses);
// - URDF has no acceleration, rated power or (in urdfdom) gear ratio: they stay 0, 0 and 1 (unknown);
// - joint i's LinkInertial is its child link's <inertial> plus those of every link fixed to it (recursively
//   through fixed joints, including the links after the last movable joint), in chain frame i; known = true when
//   at least one of them has an <inertial>. Links behind another movable joint off the chain are not included.
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <mutex>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/text_io.hpp"
#include "pickopt/core/robot_io.hpp"

namespace pickopt {
namespace {

constexpr double kContinuousLimitRad = 2 * M_PI;
constexpr std::size_t kLinksListed = 12;

/// Collects urdfdom's error messages (console_bridge) while one file is parsed, instead of printing them.
class CapturedLog : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) messages += (messages.empty() ? "" : "; ") + text;
  }
  std::string messages;
};

/// urdfdom 3.0.1 passes some messages built from the file's text (attribute values, names) to console_bridge as
/// the printf *format* (e.g. CONSOLE_BRIDGE_logError(stm.str().c_str()) in its joint parser), so a '%' in the
/// file made printf read arguments that do not exist (fuzzer finding F7, a SEGV in printf_positional). The file
/// is therefore parsed with every '%' replaced by a private-use character that does not occur in it; names and
/// messages read back from urdfdom get their '%' restored, names asked for are translated the same way.
class PercentGuard {
 public:
  PercentGuard(const std::string& text, const std::string& path) {
    if (text.find('%') == std::string::npos) return;
    for (char32_t c = 0xE000; c <= 0xF8FF; ++c) {  // Unicode private-use area, 3 bytes of UTF-8 each
      const std::string m = {static_cast<char>(0xE0 | (c >> 12)), static_cast<char>(0x80 | ((c >> 6) & 0x3F)),
                             static_cast<char>(0x80 | (c & 0x3F))};
      if (text.find(m) == std::string::npos) {
        marker_ = m;
        return;
      }
    }
    throw InputError({path, 0, "robot"}, "", "the file contains '%' and every Unicode private-use character (U+E000..U+F8FF)",
                     "a URDF that leaves one private-use character free (pickopt needs it to read a '%' safely)");
  }
  std::string protect(const std::string& s) const { return marker_.empty() ? s : replace(s, "%", marker_); }
  std::string restore(const std::string& s) const { return marker_.empty() ? s : replace(s, marker_, "%"); }

 private:
  static std::string replace(const std::string& s, const std::string& from, const std::string& to) {
    std::string out;
    out.reserve(s.size());
    for (std::size_t i = 0; i < s.size();) {
      if (s.compare(i, from.size(), from) == 0) {
        out += to;
        i += from.size();
      } else {
        out += s[i++];
      }
    }
    return out;
  }
  std::string marker_;  // empty: the text has no '%'
};

urdf::ModelInterfaceSharedPtr parse_urdf_text(const std::string& xml, std::string& errors) {
  static std::mutex mutex;  // console_bridge's output handler is process-global
  const std::lock_guard<std::mutex> lock(mutex);
  CapturedLog capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    capture.messages += (capture.messages.empty() ? "" : "; ") + std::string(e.what());
    model.reset();
  }
  console_bridge::restorePreviousOutputHandler();
  errors = capture.messages;
  return model;
}

Eigen::Isometry3d to_isometry(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

std::string some_link_names(const urdf::ModelInterface& model) {
  std::vector<urdf::LinkSharedPtr> links;
  model.getLinks(links);
  std::vector<std::string> names;
  for (const auto& l : links) names.push_back(l->name);
  std::sort(names.begin(), names.end());
  std::string list;
  for (std::size_t i = 0; i < names.size() && i < kLinksListed; ++i) list += (list.empty() ? "" : ", ") + names[i];
  if (names.size() > kLinksListed) list += ", ... (" + std::to_string(names.size()) + " links)";
  return list;
}

std::string joint_type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

/// Sums rigid bodies in one frame: mass, first moment and inertia about the frame origin.
struct MassSum {
  double mass = 0;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_origin = Eigen::Matrix3d::Zero();
  bool known = false;
  void add(double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& i_com) {
    mass += m;
    first_moment += m * c;
    inertia_origin += i_com + m * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());  // parallel axis
    known = true;
  }
  LinkInertial inertial() const {
    LinkInertial l;
    l.known = known;
    l.mass_kg = mass;
    if (mass > 0) l.com_m = first_moment / mass;
    l.inertia_kg_m2 = inertia_origin - mass * (l.com_m.squaredNorm() * Eigen::Matrix3d::Identity() - l.com_m * l.com_m.transpose());
    return l;
  }
};

/// Adds `link` (pose `frame_link` in the sum's frame) and every link fixed to it.
void add_fixed_subtree(const urdf::ModelInterface& model, const urdf::LinkConstSharedPtr& link,
                       const Eigen::Isometry3d& frame_link, MassSum& sum, int depth = 0) {
  if (depth > static_cast<int>(model.links_.size())) return;  // a loop cannot occur in a parsed tree; stay safe
  if (const auto& in = link->inertial) {
    const Eigen::Isometry3d at_com = frame_link * to_isometry(in->origin);
    Eigen::Matrix3d i;
    i << in->ixx, in->ixy, in->ixz, in->ixy, in->iyy, in->iyz, in->ixz, in->iyz, in->izz;
    sum.add(in->mass, at_com.translation(), at_com.linear() * i * at_com.linear().transpose());
  }
  for (const auto& cj : link->child_joints) {
    if (!cj || cj->type != urdf::Joint::FIXED) continue;
    if (const auto child = model.getLink(cj->child_link_name))
      add_fixed_subtree(model, child, frame_link * to_isometry(cj->parent_to_joint_origin_transform), sum, depth + 1);
  }
}

}  // namespace

RobotModel load_urdf_chain(const std::string& path, const std::string& base_link, const std::string& tip_link) {
  const std::string text = read_text_file(path, "URDF file", "a readable URDF (XML) file");

  // TinyXML 2.6 (under urdfdom) reads past the buffer on malformed UTF-8 (fuzzer finding F6): refuse it first.
  if (const std::size_t bad = invalid_utf8_offset(text); bad != std::string::npos) {
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(bad), '\n'));
    throw InputError({path, line, "robot"}, text.substr(bad, 4), "not valid UTF-8 text (byte " + std::to_string(bad) + ")",
                     "a URDF (XML) file in UTF-8");
  }
  const PercentGuard guard(text, path);
  std::string parse_errors;
  const urdf::ModelInterfaceSharedPtr model = parse_urdf_text(guard.protect(text), parse_errors);
  if (!model)
    throw InputError({path, 0, "robot"}, "", "URDF parse error: " + (parse_errors.empty() ? "urdfdom rejected the file" : guard.restore(parse_errors)),
                     "a well-formed URDF document with one <robot> root");

  const urdf::LinkConstSharedPtr base = model->getLink(guard.protect(base_link));
  if (!base) throw InputError({path, 0, "base_link"}, base_link, "no such link in the URDF", guard.restore(some_link_names(*model)));
  const urdf::LinkConstSharedPtr tip = model->getLink(guard.protect(tip_link));
  if (!tip) throw InputError({path, 0, "tip_link"}, tip_link, "no such link in the URDF", guard.restore(some_link_names(*model)));

  // Walk from the tip up to the base, collecting the joints (tip first).
  std::vector<urdf::JointConstSharedPtr> joints;
  const std::string root_name = model->getRoot() ? guard.restore(model->getRoot()->name) : std::string("none");
  for (urdf::LinkConstSharedPtr link = tip; link != base;) {
    const urdf::JointConstSharedPtr j = link->parent_joint;
    const urdf::LinkConstSharedPtr parent = j ? model->getLink(j->parent_link_name) : nullptr;
    if (!j || !parent)
      throw InputError({path, 0, "tip_link"}, tip_link, "link '" + tip_link + "' is not a descendant of '" + base_link + "'",
                       "a tip link below the base link in the URDF tree (root: '" + root_name + "')");
    if (joints.size() > model->links_.size())  // a parent chain longer than the link count goes round a loop
      throw InputError({path, 0, "tip_link"}, tip_link, "the chain above '" + tip_link + "' is a kinematic loop (joint '" + guard.restore(j->name) + "' repeats)",
                       "a URDF tree (every link has one parent, no cycles)");
    joints.push_back(j);
    link = parent;
  }
  std::reverse(joints.begin(), joints.end());

  RobotModel robot;
  robot.name = guard.restore(model->getName());
  robot.source = path;
  robot.description = "URDF chain " + base_link + " -> " + tip_link + " of " + path;
  robot.analytic_ik = false;
  Eigen::Isometry3d pending = Eigen::Isometry3d::Identity();  // fixed transforms since the last movable joint
  std::vector<urdf::LinkConstSharedPtr> moved_links;          // child link of each movable joint
  for (const auto& j : joints) {
    const std::string joint_name = guard.restore(j->name);
    const Eigen::Isometry3d origin = to_isometry(j->parent_to_joint_origin_transform);
    if (j->type == urdf::Joint::FIXED) {
      pending = pending * origin;
      continue;
    }
    if (j->type != urdf::Joint::REVOLUTE && j->type != urdf::Joint::CONTINUOUS)
      throw InputError({path, 0, joint_name}, joint_type_name(j->type), "unsupported joint type in the chain",
                       "revolute, continuous or fixed joints");
    if (j->mimic)
      throw InputError({path, 0, joint_name}, "mimic " + guard.restore(j->mimic->joint_name), "mimic joints are not supported in a chain",
                       "independent revolute or continuous joints");
    const Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
    if (!(axis.norm() > 1e-12))
      throw InputError({path, 0, joint_name + ".axis"}, "0 0 0", "zero joint axis", "a non-zero axis vector");
    if (robot.chain.size() == static_cast<std::size_t>(kMaxJoints))
      throw InputError({path, 0, "tip_link"}, tip_link, "the chain " + base_link + " -> " + tip_link + " has too many movable joints",
                       "at most " + std::to_string(kMaxJoints) + " revolute or continuous joints");
    ChainJoint cj;
    cj.pre = pending * origin;
    cj.axis = axis.normalized();
    robot.chain.push_back(cj);
    moved_links.push_back(model->getLink(j->child_link_name));
    pending = Eigen::Isometry3d::Identity();

    JointSpec spec;
    spec.name = joint_name;
    if (j->type == urdf::Joint::CONTINUOUS) {
      spec.lower_rad = -kContinuousLimitRad;
      spec.upper_rad = kContinuousLimitRad;
    } else {
      if (!j->limits)
        throw InputError({path, 0, joint_name + ".limit"}, "", "revolute joint without <limit>", "<limit lower= upper= velocity=>");
      if (!(j->limits->lower < j->limits->upper))
        throw InputError({path, 0, joint_name + ".limit"}, std::to_string(j->limits->lower) + ", " + std::to_string(j->limits->upper),
                         "lower limit must be below the upper limit", "lower < upper");
      spec.lower_rad = j->limits->lower;
      spec.upper_rad = j->limits->upper;
    }
    if (j->limits) spec.max_velocity_rad_s = j->limits->velocity;
    spec.max_acceleration_rad_s2 = 0;  // unknown: URDF has no acceleration limit
    spec.rated_power_w = 0;            // unknown
    spec.gear_ratio = 1;               // AUBO's <property ratio> is not parsed by urdfdom
    robot.joints.push_back(spec);
  }
  if (robot.chain.empty())
    throw InputError({path, 0, "tip_link"}, tip_link, "no revolute or continuous joint between '" + base_link + "' and '" + tip_link + "'",
                     "a chain with at least one movable joint");
  robot.chain.back().post = pending;  // trailing fixed joints: tip_link pose = flange, tool stays identity
  for (std::size_t i = 0; i < moved_links.size(); ++i) {
    // Chain frame i is the child link's frame, except the last, which `post` moved on to tip_link.
    const Eigen::Isometry3d frame_link = i + 1 == moved_links.size() ? pending.inverse() : Eigen::Isometry3d::Identity();
    MassSum sum;
    if (moved_links[i]) add_fixed_subtree(*model, moved_links[i], frame_link, sum);
    robot.joints[i].link = sum.inertial();
  }
  return robot;
}

}  // namespace pickopt
