// Joint wear and the wear ledger (wear.hpp).
#include "pickopt/energy/wear.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "pickopt/core/file_output.hpp"
#include "pickopt/core/options.hpp"
#include "pickopt/core/text_io.hpp"
#include "pickopt/energy/joint_weights.hpp"

namespace pickopt::energy {
namespace {

using nlohmann::json;
constexpr const char* kFormat = "pickopt-wear-ledger";
constexpr int kVersion = 1;
constexpr double kDeg = 180.0 / M_PI;

double reduction_factor(const RobotModel& robot, std::size_t i, const WearOptions& o) {
  const double f = o.inner_factor > 0 ? o.inner_factor : robot.joints[i].gear_ratio;
  if (!(f > 0) || !std::isfinite(f))
    throw InputError({robot.source, 0, fmt::format("joints[{}].gear_ratio", i)}, format_number(f), "the reduction factor must be positive",
                     "a gear ratio > 0 (motor turns per output turn)");
  return f;
}

struct LifeAngles {
  double inner_deg, outer_deg;
};
LifeAngles life_angles(const RobotModel& robot, std::size_t i) {
  const RotorSpec& r = robot.joints[i].rotor;
  const InputError::Where at{robot.source, 0, fmt::format("joints[{}].rotor", i)};
  for (const double v : {r.inner_rated_speed_rpm, r.outer_rated_speed_rpm, r.life_h})
    if (!(v > 0) || !std::isfinite(v))
      throw InputError(at, fmt::format("inner {} rpm, outer {} rpm, life {} h", format_number(r.inner_rated_speed_rpm),
                                       format_number(r.outer_rated_speed_rpm), format_number(r.life_h)),
                       "joint " + robot.joints[i].name + ": rotor wear needs rated speeds and a life",
                       "rotor: {inner_rated_speed_rpm: > 0, outer_rated_speed_rpm: > 0, life_h: > 0}");
  return {rotor_life_angle_deg(r.inner_rated_speed_rpm, r.life_h), rotor_life_angle_deg(r.outer_rated_speed_rpm, r.life_h)};
}

json joint_json(const JointWear& j) {
  return {{"name", j.name},
          {"outer_rotation_deg", j.outer_rotation_deg},
          {"inner_rotation_deg", j.inner_rotation_deg},
          {"outer_loss_ratio", j.outer_loss_ratio},
          {"inner_loss_ratio", j.inner_loss_ratio},
          {"gear_damage", j.gear_damage}};
}

json joints_json(const std::vector<JointWear>& joints) {
  json a = json::array();
  for (const auto& j : joints) a.push_back(joint_json(j));
  return a;
}

/// A ledger file's reader: every problem an InputError naming the file and the key path.
struct LedgerReader {
  const std::string& path;
  [[noreturn]] void fail(const std::string& key, const std::string& value, const std::string& what) const {
    throw InputError({path, 0, key}, value, what, "a wear ledger written by pickopt wear (format " + std::string(kFormat) + ", version 1)");
  }
  const json& member(const json& o, const std::string& key, const std::string& at) const {
    if (!o.is_object() || !o.contains(key)) fail(at + key, "", "missing");
    return o[key];
  }
  std::string text(const json& o, const std::string& key, const std::string& at) const {
    const json& v = member(o, key, at);
    if (!v.is_string()) fail(at + key, printable(v.dump(), 40), "not a string");
    return v.get<std::string>();
  }
  double number(const json& o, const std::string& key, const std::string& at) const {
    const json& v = member(o, key, at);
    if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0) fail(at + key, printable(v.dump(), 40), "not a finite number >= 0");
    return v.get<double>();
  }
  std::vector<JointWear> joints(const json& o, const std::string& at) const {
    const json& a = member(o, "joints", at);
    if (!a.is_array() || a.empty() || a.size() > static_cast<std::size_t>(kMaxJoints)) fail(at + "joints", "", "not a list of 1 to 12 joints");
    std::vector<JointWear> out;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string p = fmt::format("{}joints[{}].", at, i);
      JointWear j;
      j.name = text(a[i], "name", p);
      j.outer_rotation_deg = number(a[i], "outer_rotation_deg", p);
      j.inner_rotation_deg = number(a[i], "inner_rotation_deg", p);
      j.outer_loss_ratio = number(a[i], "outer_loss_ratio", p);
      j.inner_loss_ratio = number(a[i], "inner_loss_ratio", p);
      j.gear_damage = number(a[i], "gear_damage", p);
      out.push_back(j);
    }
    return out;
  }
};

bool near(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max({1.0, std::abs(a), std::abs(b)}); }

}  // namespace

std::vector<JointWear> rotation_wear(const RobotModel& robot, const std::vector<JointVector>& path, const WearOptions& options) {
  const std::size_t n = robot.dof();
  std::vector<JointWear> out(n);
  std::vector<LifeAngles> life;
  std::vector<double> factor;
  for (std::size_t i = 0; i < n; ++i) {
    out[i].name = robot.joints[i].name;
    life.push_back(life_angles(robot, i));
    factor.push_back(reduction_factor(robot, i, options));
  }
  for (std::size_t k = 0; k < path.size(); ++k)
    if (path[k].size() != static_cast<Eigen::Index>(n) || !path[k].allFinite())
      throw InputError({robot.source, 0, "path"}, fmt::format("configuration {} ({} values)", k, path[k].size()),
                       "not a finite configuration of this robot", fmt::format("{} joint angles", n));
  for (std::size_t k = 1; k < path.size(); ++k)
    for (std::size_t i = 0; i < n; ++i)
      out[i].outer_rotation_deg += std::abs(path[k][static_cast<Eigen::Index>(i)] - path[k - 1][static_cast<Eigen::Index>(i)]) * kDeg;
  for (std::size_t i = 0; i < n; ++i) {
    out[i].inner_rotation_deg = out[i].outer_rotation_deg * factor[i];
    out[i].outer_loss_ratio = rotor_loss_ratio(out[i].outer_rotation_deg, life[i].outer_deg);  // Ma eq. 7
    out[i].inner_loss_ratio = rotor_loss_ratio(out[i].inner_rotation_deg, life[i].inner_deg);
  }
  return out;
}

double gear_damage(const GearRating& r, double input_speed_rpm, double torque_nm, double dt_s, const InputError::Where& where) {
  for (const double v : {r.rated_torque_nm, r.rated_input_speed_rpm, r.rated_life_h})
    if (!(v > 0) || !std::isfinite(v))
      throw InputError(where, fmt::format("T_N {} Nm, n_N {} rpm, L_n {} h", format_number(r.rated_torque_nm), format_number(r.rated_input_speed_rpm),
                                          format_number(r.rated_life_h)),
                       "gear damage needs a rated torque, input speed and life", "all > 0");
  // Harmonic Drive rating rule L50 = L_n (n_N / n_av) (T_N / T_av)^3, as life used per running interval
  const double t = std::abs(torque_nm);
  return std::abs(input_speed_rpm) * t * t * t * (dt_s / 3600.0) / (r.rated_life_h * r.rated_input_speed_rpm * std::pow(r.rated_torque_nm, 3));
}

GearRating gear_rating(const RobotModel& robot, std::size_t i) {
  const RotorSpec& r = robot.joints.at(i).rotor;
  if (!(r.rated_torque_nm > 0) || !std::isfinite(r.rated_torque_nm))
    throw InputError({robot.source.empty() ? robot.name : robot.source, 0, fmt::format("joints[{}].rotor.rated_torque_nm", i)},
                     format_number(r.rated_torque_nm), "joint " + robot.joints[i].name + ": gear damage needs the reducer's rated output torque",
                     "rotor: {rated_torque_nm: > 0} (Nm, output side) in the robot description");
  life_angles(robot, i);  // rated speeds and life, with their own message
  return {r.rated_torque_nm, r.inner_rated_speed_rpm, r.life_h};
}

bool has_gear_ratings(const RobotModel& robot) {
  for (const auto& j : robot.joints)
    if (!(j.rotor.rated_torque_nm > 0) || !(j.rotor.inner_rated_speed_rpm > 0) || !(j.rotor.life_h > 0)) return false;
  return !robot.joints.empty();
}

GearDamageModel::GearDamageModel(const RobotModel& robot, const WearOptions& options) {
  const auto n = static_cast<Eigen::Index>(robot.dof());
  scale_ = JointVector::Zero(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const GearRating g = gear_rating(robot, k);
    // Harmonic Drive rating rule as life used: |n_in| |tau|^3 dt / (L_n n_N T_N^3), n in rpm, t in hours
    const double rpm_per_rad_s = reduction_factor(robot, k, options) * 60.0 / (2 * M_PI);
    scale_[i] = rpm_per_rad_s / 3600.0 / (g.rated_life_h * g.rated_input_speed_rpm * std::pow(g.rated_torque_nm, 3));
  }
}

JointVector GearDamageModel::damage(const JointVector& cubic_load) const {
  if (cubic_load.size() != scale_.size())
    throw std::invalid_argument(fmt::format("GearDamageModel::damage: {} cubic loads for {} joints", cubic_load.size(), scale_.size()));
  return cubic_load.cwiseProduct(scale_);
}

void accumulate(std::vector<JointWear>& a, const std::vector<JointWear>& b) {
  if (a.size() != b.size()) throw std::invalid_argument("accumulate: joint counts differ");
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].name != b[i].name) throw std::invalid_argument("accumulate: joint names differ: " + a[i].name + " vs " + b[i].name);
    a[i].outer_rotation_deg += b[i].outer_rotation_deg;
    a[i].inner_rotation_deg += b[i].inner_rotation_deg;
    a[i].outer_loss_ratio += b[i].outer_loss_ratio;
    a[i].inner_loss_ratio += b[i].inner_loss_ratio;
    a[i].gear_damage += b[i].gear_damage;
  }
}

std::string wear_fingerprint(const RobotModel& robot, const WearOptions& options) {
  std::string f = robot.name;
  for (std::size_t i = 0; i < robot.dof(); ++i) {
    const LifeAngles l = life_angles(robot, i);
    f += fmt::format(";{}:x{:.12g}:{:.12g}/{:.12g}deg", robot.joints[i].name, reduction_factor(robot, i, options), l.inner_deg, l.outer_deg);
  }
  return f;
}

double WearLedger::hours() const {
  double s = 0;
  for (const auto& t : tasks) s += t.task_time_s;
  return s / 3600.0;
}

WearLedger new_wear_ledger(const RobotModel& robot, const WearOptions& options) {
  WearLedger l;
  l.robot = robot.name;
  l.fingerprint = wear_fingerprint(robot, options);
  for (const auto& j : robot.joints) l.joints.push_back(JointWear{j.name});
  return l;
}

WearLedger read_wear_ledger(const std::string& path) {
  const std::string text = read_text_file(path, "wear ledger", "a wear ledger written by pickopt wear");
  check_nesting_depth(text, path);
  const json j = json::parse(text, nullptr, false);
  const LedgerReader r{path};
  if (j.is_discarded() || !j.is_object()) r.fail("", "", "not a JSON object (a truncated or foreign file)");
  if (r.text(j, "format", "") != kFormat) r.fail("format", printable(j["format"].get<std::string>(), 40), "not a wear ledger");
  const json& v = r.member(j, "version", "");
  if (!v.is_number_integer() || v.get<std::int64_t>() != kVersion) r.fail("version", printable(v.dump(), 20), "unsupported version");
  WearLedger l;
  l.robot = r.text(j, "robot", "");
  l.fingerprint = r.text(j, "fingerprint", "");
  l.joints = r.joints(j, "");
  const json& tasks = r.member(j, "tasks", "");
  if (!tasks.is_array()) r.fail("tasks", "", "not a list");
  std::vector<JointWear> sum = l.joints;
  for (auto& s : sum) s = JointWear{s.name};
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    const std::string p = fmt::format("tasks[{}].", k);
    LedgerTask t;
    t.source = r.text(tasks[k], "source", p);
    t.task_time_s = r.number(tasks[k], "task_time_s", p);
    t.joints = r.joints(tasks[k], p);
    for (std::size_t i = 0; i < t.joints.size() && i < sum.size(); ++i)
      if (t.joints.size() != sum.size() || t.joints[i].name != sum[i].name)
        r.fail(p + "joints", t.joints[i].name, "the task's joints are not the ledger's");
    accumulate(sum, t.joints);
    l.tasks.push_back(std::move(t));
  }
  for (std::size_t i = 0; i < sum.size(); ++i) {
    const JointWear &a = sum[i], &b = l.joints[i];
    if (!near(a.outer_rotation_deg, b.outer_rotation_deg) || !near(a.inner_rotation_deg, b.inner_rotation_deg) ||
        !near(a.outer_loss_ratio, b.outer_loss_ratio) || !near(a.inner_loss_ratio, b.inner_loss_ratio) || !near(a.gear_damage, b.gear_damage))
      r.fail(fmt::format("joints[{}]", i), b.name, "the totals are not the sum of the tasks (an edited or damaged ledger)");
  }
  return l;
}

void write_wear_ledger(const std::string& path, const WearLedger& l, const InputError::Where& where) {
  json tasks = json::array();
  for (const auto& t : l.tasks) tasks.push_back({{"source", t.source}, {"task_time_s", t.task_time_s}, {"joints", joints_json(t.joints)}});
  const json j{{"format", kFormat}, {"version", kVersion},         {"robot", l.robot},
               {"fingerprint", l.fingerprint}, {"joints", joints_json(l.joints)}, {"tasks", tasks}};
  write_file_atomically(path, j.dump(1) + "\n", where);
}

void add_task(WearLedger& l, const std::string& robot, const std::string& fingerprint, const LedgerTask& task, const InputError::Where& where) {
  if (robot != l.robot) throw InputError(where, robot, "the ledger is of robot '" + l.robot + "'", "a plan of " + l.robot + ", or another ledger");
  if (fingerprint != l.fingerprint)
    throw InputError(where, robot, "the ledger's robot '" + l.robot + "' has other joints or rotors (" + l.fingerprint + ")",
                     "a plan of the same robot description, or another ledger");
  if (task.joints.size() != l.joints.size()) throw InputError(where, std::to_string(task.joints.size()) + " joints", "not the ledger's joints", std::to_string(l.joints.size()));
  for (std::size_t i = 0; i < task.joints.size(); ++i)
    if (task.joints[i].name != l.joints[i].name) throw InputError(where, task.joints[i].name, "not the ledger's joint", l.joints[i].name);
  accumulate(l.joints, task.joints);
  l.tasks.push_back(task);
}

std::vector<JointForecast> forecast(const WearLedger& l, double threshold, const InputError::Where& where) {
  if (!(threshold > 0) || !(threshold <= 1))
    throw InputError(where, format_number(threshold), "out of range", "a fraction of the rated life in (0, 1]");
  std::vector<JointForecast> out;
  const double tasks = static_cast<double>(l.tasks.size());
  const double hours_per_task = tasks > 0 ? l.hours() / tasks : 0;
  for (const auto& j : l.joints) {
    const std::pair<const char*, double> measures[] = {{"inner rotor", j.inner_loss_ratio}, {"outer rotor", j.outer_loss_ratio}, {"gear", j.gear_damage}};
    JointForecast f;
    f.name = j.name;
    f.tasks_left = std::numeric_limits<double>::infinity();
    f.limiting = "inner rotor";
    for (const auto& [what, used] : measures) {
      const double per_task = tasks > 0 ? used / tasks : 0;
      const double left = used >= threshold ? 0 : per_task > 0 ? (threshold - used) / per_task : std::numeric_limits<double>::infinity();
      if (left < f.tasks_left || (std::isinf(f.tasks_left) && used > f.used)) {
        f.tasks_left = left;
        f.limiting = what;
        f.used = used;
      }
    }
    f.hours_left = std::isinf(f.tasks_left) ? f.tasks_left : f.tasks_left * hours_per_task;
    out.push_back(f);
  }
  return out;
}

}  // namespace pickopt::energy
