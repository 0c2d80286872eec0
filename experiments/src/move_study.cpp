// Energy predictors against the dynamics model, move by move (move_study.hpp).
#include "pickopt/experiments/move_study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/options.hpp"
#include "pickopt/core/text_io.hpp"

namespace pickopt::experiments {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = 180.0 / M_PI;

double sum_abs_delta(const JointVector& a, const JointVector& b) { return (a - b).cwiseAbs().sum(); }

// A waypoint's branch: uniformly drawn, or the one nearest `from` (least sum |dtheta|, the first on a tie).
const JointVector& branch_of(const Waypoint& w, const JointVector* from, BranchChoice choice, Rng& rng) {
  if (!from || choice == BranchChoice::Random) return w.branches[rng.below(static_cast<std::uint32_t>(w.branches.size()))];
  std::size_t best = 0;
  for (std::size_t i = 1; i < w.branches.size(); ++i)
    if (sum_abs_delta(w.branches[i], *from) < sum_abs_delta(w.branches[best], *from)) best = i;
  return w.branches[best];
}

}  // namespace

double pearson_r(std::span<const double> x, std::span<const double> y) {
  const std::size_t n = x.size();
  if (n != y.size() || n < 2) return kNaN;
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) mx += x[i], my += y[i];
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxx = 0, syy = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = x[i] - mx, dy = y[i] - my;
    sxx += dx * dx;
    syy += dy * dy;
    sxy += dx * dy;
  }
  // a constant sample (to rounding) has no correlation with anything
  const auto spread_ok = [n](double ss, double mean) { return std::sqrt(ss / static_cast<double>(n)) > 1e-12 * std::max(1.0, std::abs(mean)); };
  if (!spread_ok(sxx, mx) || !spread_ok(syy, my)) return kNaN;
  return std::clamp(sxy / std::sqrt(sxx * syy), -1.0, 1.0);
}

double partial_r(std::span<const double> x, std::span<const double> y, std::span<const double> z) {
  const double rxy = pearson_r(x, y), rxz = pearson_r(x, z), ryz = pearson_r(y, z);
  if (std::isnan(rxy) || std::isnan(rxz) || std::isnan(ryz)) return kNaN;
  const double d = (1 - rxz * rxz) * (1 - ryz * ryz);
  if (1 - std::abs(rxz) < 1e-12 || 1 - std::abs(ryz) < 1e-12 || !(d > 0)) return kNaN;
  return std::clamp((rxy - rxz * ryz) / std::sqrt(d), -1.0, 1.0);
}

std::vector<JointMove> random_moves(const RobotModel& robot, double range_deg, std::size_t count, const energy::MotionOptions& motion,
                                    Rng& rng) {
  if (!(range_deg > 0 && range_deg <= 360))
    throw InputError({"option", 0, "range_deg"}, format_number(range_deg), "joint range out of range", "(0, 360] degrees");
  const auto n = static_cast<Eigen::Index>(robot.dof());
  JointVector lo(n), hi(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const JointSpec& js = robot.joints[static_cast<std::size_t>(j)];
    const double mid = (js.lower_rad + js.upper_rad) / 2, half = std::min(range_deg / kDeg, (js.upper_rad - js.lower_rad) / 2);
    lo[j] = std::max(js.lower_rad, mid - half);
    hi[j] = std::min(js.upper_rad, mid + half);
  }
  auto draw = [&] {
    JointVector q(n);
    for (Eigen::Index j = 0; j < n; ++j) q[j] = rng.uniform(lo[j], hi[j]);
    return q;
  };
  std::vector<JointMove> out;
  out.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    JointMove m;
    m.kind = "random";
    m.from = draw();
    m.to = draw();
    m.motion = motion;
    out.push_back(std::move(m));
  }
  return out;
}

std::vector<JointMove> picking_moves(const PickScene& scene, const PickCycles& cycles, const PickingMoveOptions& options, std::size_t count,
                                     const energy::MotionOptions& motion, Rng& rng) {
  const std::size_t n = cycles.cycles.size();
  if (n == 0) throw InfeasibleError("the picking scene " + scene.source + " has no reachable fruit: no picking move to draw");
  const bool drop = !scene.drop_offs.empty();
  const energy::MotionOptions pick_motion = energy::pick_segment_options(motion, options.speed_ratio_k);
  // kinds and their weights in a plan of every fruit: one start, per fruit one approach, deliver and between
  struct Kind {
    const char* name;
    std::size_t weight;
  };
  std::vector<Kind> kinds{{"start", 1}, {"approach", n}};
  if (drop) kinds.push_back({"deliver", n});
  if (drop || n >= 2) kinds.push_back({"between", n});
  std::size_t total = 0;
  for (const auto& k : kinds) total += k.weight;
  auto other_fruit = [&](std::size_t f) {  // uniformly one of the other fruits (f itself when it is the only one)
    if (n < 2) return f;
    const std::size_t g = rng.below(static_cast<std::uint32_t>(n - 1));
    return g >= f ? g + 1 : g;
  };
  std::vector<JointMove> out;
  out.reserve(count);
  const std::size_t max_draws = 100 * count + 1000;
  for (std::size_t draws = 0; out.size() < count; ++draws) {
    if (draws >= max_draws)
      throw InfeasibleError(fmt::format("the picking scene {} gave {} moves of positive duration in {} draws (of {} asked): its waypoints "
                                        "coincide", scene.source, out.size(), draws, count));
    std::size_t u = rng.below(static_cast<std::uint32_t>(total)), k = 0;
    while (u >= kinds[k].weight) u -= kinds[k++].weight;
    const std::string kind = kinds[k].name;
    const std::size_t f = rng.below(static_cast<std::uint32_t>(n));
    const PickCycle& c = cycles.cycles[f];
    JointMove m;
    m.kind = kind;
    m.motion = motion;
    if (kind == "start") {
      m.from = scene.initial;
      m.to = branch_of(c.pre_pick, &m.from, options.branch, rng);
    } else if (kind == "approach") {
      m.from = branch_of(c.pre_pick, nullptr, options.branch, rng);
      m.to = branch_of(c.pick, &m.from, options.branch, rng);
      m.motion = pick_motion;
    } else if (kind == "deliver") {
      m.from = branch_of(c.pick, nullptr, options.branch, rng);
      m.to = branch_of(cycles.drop_offs[c.drop_off], &m.from, options.branch, rng);
    } else {  // between: from where the previous fruit f left the arm to the next fruit's pre-pick
      m.from = branch_of(drop ? cycles.drop_offs[c.drop_off] : c.pick, nullptr, options.branch, rng);
      m.to = branch_of(cycles.cycles[other_fruit(f)].pre_pick, &m.from, options.branch, rng);
    }
    if (energy::segment_time(scene.robot, m.from, m.to, m.motion).time_s > 0) out.push_back(std::move(m));
  }
  return out;
}

std::vector<std::string> move_predictor_names() { return {"ma-proxy", "time", "rotation"}; }

std::string move_predictor_summary(const std::string& name) {
  if (name == "ma-proxy") return "Ma et al. 2023's weighted rotation sum_i w_i |dtheta_i| (section 4.2.1, Table 3 weights), weight x deg";
  if (name == "time") return "the synchronised motion time alone (s)";
  if (name == "rotation") return "the unweighted joint rotation sum_i |dtheta_i| (deg)";
  return "";
}

std::string move_predictor_unit(const std::string& name) {
  if (name == "ma-proxy") return "weight x deg";
  if (name == "time") return "s";
  if (name == "rotation") return "deg";
  return "";
}

MoveStudy study_moves(const RobotModel& robot, const std::vector<JointMove>& moves, const std::string& predictor,
                      const energy::EnergyOptions& reference) {
  const auto names = move_predictor_names();
  if (std::find(names.begin(), names.end(), predictor) == names.end())
    throw InputError({"option", 0, "method"}, predictor, "unknown move predictor" + did_you_mean(predictor, names), "ma-proxy, time, rotation");
  const energy::DynamicsEnergyModel dynamics(robot, reference);
  const energy::MaProxyEnergyModel proxy(robot);
  auto value = [&](const JointVector& a, const JointVector& b, const energy::MotionOptions& o, double time_s) {
    if (predictor == "ma-proxy") return proxy.move(a, b, o).weighted_rotation_deg;  // Ma et al. 2023 4.2.1: f = sum_i w_i |dtheta_i|
    if (predictor == "time") return time_s;
    return sum_abs_delta(a, b) * kDeg;
  };
  MoveStudy s;
  std::vector<double> v, t, e, er, dv, dw, vps, eps;
  std::size_t negative = 0;
  for (const auto& m : moves) {
    MoveRecord r;
    r.kind = m.kind;
    const energy::MoveEnergy ab = dynamics.move(m.from, m.to, m.motion), ba = dynamics.move(m.to, m.from, m.motion);
    r.time_s = ab.duration_s;
    r.value = value(m.from, m.to, m.motion, ab.duration_s);
    r.value_reverse = value(m.to, m.from, m.motion, ba.duration_s);
    r.energy_j = ab.energy_j;
    r.energy_reverse_j = ba.energy_j;
    r.work_j = ab.mechanical_work_j;
    r.work_reverse_j = ba.mechanical_work_j;
    negative += r.work_j < 0;
    v.push_back(r.value);
    t.push_back(r.time_s);
    e.push_back(r.energy_j);
    er.push_back(r.energy_reverse_j);
    dv.push_back(r.energy_j - r.energy_reverse_j);
    dw.push_back(r.work_j - r.work_reverse_j);
    if (r.time_s > 0) {
      vps.push_back(r.value / r.time_s);
      eps.push_back(r.energy_j / r.time_s);
    }
    s.moves.push_back(std::move(r));
  }
  s.r_energy = pearson_r(v, e);
  s.r_time_energy = pearson_r(t, e);
  s.r_value_time = pearson_r(v, t);
  s.partial_r_given_time = partial_r(v, e, t);
  s.r_per_second = pearson_r(vps, eps);
  s.r_reverse = pearson_r(e, er);
  s.r_asymmetry_work = pearson_r(dv, dw);
  if (!moves.empty()) {
    const auto [lo, hi] = std::minmax_element(e.begin(), e.end());
    s.energy_min_j = *lo;
    s.energy_max_j = *hi;
    double se = 0, st = 0;
    for (std::size_t i = 0; i < e.size(); ++i) se += e[i], st += t[i];
    s.energy_mean_j = se / static_cast<double>(e.size());
    s.time_mean_s = st / static_cast<double>(t.size());
    s.negative_work_share = static_cast<double>(negative) / static_cast<double>(moves.size());
  }
  return s;
}

}  // namespace pickopt::experiments
