// One multi-arm allocation run (allocate.hpp).
#include "pickopt/experiments/allocate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "pickopt/core/ik.hpp"
#include "pickopt/core/text_io.hpp"

namespace pickopt::experiments {
namespace {

using nlohmann::json;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Index of the branch nearest `reference` (least sum |dq|).
const JointVector& nearest(const std::vector<JointVector>& branches, const JointVector& reference) {
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(reference.size());
  return branches[static_cast<std::size_t>(closest_solution(branches, reference, ones))];
}

json rows(const std::vector<std::size_t>& fruits) {
  json a = json::array();
  for (const auto f : fruits) a.push_back(f + 1);  // 1-based rows of the fruit file
  return a;
}

json arm_numbers(std::uint32_t mask) {
  json a = json::array();
  for (std::size_t k = 0; k < allocation::kMaxArms; ++k)
    if (mask >> k & 1u) a.push_back(k + 1);
  return a;
}

/// One arm's time matrix; pairs with a fruit the arm does not reach are +inf (MatrixCost refuses them; never read).
class ArmTimes final : public CostModel {
 public:
  ArmTimes(std::size_t n, std::vector<double> m) : n_(n), m_(std::move(m)) {}
  std::size_t size() const override { return n_; }
  double cost(std::size_t from, std::size_t to) const override { return m_[from * n_ + to]; }
  std::string kind() const override { return "allocation-time"; }

 private:
  std::size_t n_;
  std::vector<double> m_;
};

/// The closed tour's cost under one arm's cost model.
double tour_cost(const CostModel& c, const std::vector<std::size_t>& order) {
  double t = 0;
  std::size_t at = 0;
  for (const auto f : order) t += c.cost(at, f + 1), at = f + 1;
  return t + c.cost(at, 0);
}

}  // namespace

std::vector<std::shared_ptr<const CostModel>> allocation_time_costs(const allocation::LayoutProblem& lp, double dwell_s,
                                                                   const energy::MotionOptions& motion) {
  std::vector<std::shared_ptr<const CostModel>> out;
  const std::size_t n = lp.problem.fruits.size() + 1;
  for (std::size_t a = 0; a < lp.scenes.size(); ++a) {
    const PickScene& scene = lp.scenes[a];
    const RobotModel& robot = scene.robot;
    // per node: the configuration moves start from (pre-pick; the home), the approach time and the dwell
    std::vector<JointVector> pre(n, scene.initial);
    std::vector<double> approach(n, 0), dwell(n, 0);
    std::vector<bool> reached(n, false);
    reached[0] = true;
    for (std::size_t f = 0; f + 1 < n; ++f) {
      const int k = lp.cycle_of[a][f];
      if (k < 0) continue;
      const PickCycle& c = lp.cycles[a].cycles[static_cast<std::size_t>(k)];
      pre[f + 1] = nearest(c.pre_pick.branches, scene.initial);
      const JointVector& pick = nearest(c.pick.branches, pre[f + 1]);
      approach[f + 1] = energy::segment_time(robot, pre[f + 1], pick, motion).time_s;
      dwell[f + 1] = dwell_s;
      reached[f + 1] = true;
    }
    std::vector<double> m(n * n, kInf);
    for (std::size_t i = 0; i < n; ++i) {
      if (!reached[i]) continue;
      m[i * n + i] = 0;
      for (std::size_t j = i + 1; j < n; ++j) {
        if (!reached[j]) continue;
        const double c = energy::segment_time(robot, pre[i], pre[j], motion).time_s + approach[i] + approach[j] + 0.5 * (dwell[i] + dwell[j]);
        m[i * n + j] = m[j * n + i] = c;
      }
    }
    out.push_back(std::make_shared<const ArmTimes>(n, std::move(m)));
  }
  return out;
}

std::vector<Eigen::Vector2d> parse_bases(const std::string& text, const InputError::Where& where) {
  std::vector<Eigen::Vector2d> out;
  std::string list = text;  // bases are separated by ';' or white space
  std::replace_if(list.begin(), list.end(), [](char c) { return c == ' ' || c == '\t'; }, ';');
  for (const auto& cell : split_trimmed(list, ';')) {
    if (cell.empty()) continue;
    const auto xy = split_trimmed(cell, ',');
    if (xy.size() != 2) throw InputError(where, cell, "expected x,y", "bases as x,y;x,y;... in metres");
    out.emplace_back(parse_real(xy[0], where, -1e3, 1e3), parse_real(xy[1], where, -1e3, 1e3));
  }
  if (out.empty() || out.size() > allocation::kMaxArms)
    throw InputError(where, text, "no bases or too many", fmt::format("1 to {} bases x,y;x,y;... in metres", allocation::kMaxArms));
  return out;
}

AllocateOutcome run_allocate(const AllocateRequest& q) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto method = allocation::allocation_methods().create(q.method, q.method_settings, q.method_where);
  AllocateOutcome o;
  o.objective = q.objective == AllocationObjective::Time ? "time" : "distance";
  std::vector<std::shared_ptr<const CostModel>> times;
  if (q.layout) {
    allocation::LayoutProblem lp = allocation::layout_problem(*q.layout, q.fruits, q.fruits_source);
    times = allocation_time_costs(lp, q.layout->dwell_s, q.motion);
    o.problem = std::move(lp.problem);
    o.fits = std::move(lp.fits);
    o.reach = q.layout->reach == allocation::ReachModel::Ik ? "ik" : "circle";
    if (q.objective == AllocationObjective::Time) {
      if (q.layout->reach != allocation::ReachModel::Ik)
        throw InputError(q.objective_where, "time", "the time objective needs the IK branches of every reached fruit, which reach: circle does not guarantee",
                         fmt::format("reach: ik in {}, or the distance objective", q.layout->source));
      o.problem.costs = times;
      o.problem.cost_unit = "s";
    }
  } else {
    if (q.objective == AllocationObjective::Time)
      throw InputError(q.objective_where, "time", "the idealised row (--arms) has no robots to time", "distance, or a layout file with robots (--layout)");
    o.problem = allocation::row_problem(q.row, q.fruits, q.fruits_source);
    o.reach = "disc";
    o.reach_radius_m = q.row.reach_radius_m;
  }
  o.result = method->allocate(o.problem, q.sequencer);
  o.regions = allocation::regions(o.problem);
  o.separation = allocation::closest_approach(o.problem, o.result.arms);
  for (std::size_t a = 0; a < o.result.arms.size(); ++a)
    o.arm_time_s.push_back(times.empty() ? std::numeric_limits<double>::quiet_NaN() : tour_cost(*times[a], o.result.arms[a].order));
  o.runtime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return o;
}

json allocate_json(const AllocateOutcome& o) {
  const auto& r = o.result;
  json arms = json::array(), reg = json::array();
  for (std::size_t a = 0; a < r.arms.size(); ++a) {
    std::vector<std::size_t> fruits = r.arms[a].order;
    std::sort(fruits.begin(), fruits.end());
    json arm{{"arm", a + 1},
             {"name", o.problem.arms[a].name},
             {"fruits", rows(fruits)},
             {"order", rows(r.arms[a].order)},
             {"length", r.arms[a].length_m},
             {"cost", r.arms[a].cost},
             {"task_volume", fruits.size()},
             {"tour_proven_optimal", r.arms[a].proven_optimal}};
    arm["time_s"] = std::isfinite(o.arm_time_s[a]) ? json(o.arm_time_s[a]) : json(nullptr);
    arm["base_xy_m"] = {o.problem.arms[a].base.x(), o.problem.arms[a].base.y()};
    arm["home_xy_m"] = {o.problem.arms[a].home.x(), o.problem.arms[a].home.y()};
    arms.push_back(arm);
  }
  for (const auto& g : o.regions) reg.push_back({{"arms", arm_numbers(g.arms)}, {"fruits", g.fruits.size()}, {"rows", rows(g.fruits)}});
  json doc{{"method", r.method},
           {"objective", o.objective},
           {"makespan", r.makespan},
           {"makespan_unit", o.problem.cost_unit == "s" ? "s (the slowest arm's closed tour: motion time + dwell)"
                                                        : "m (the longest arm's closed tour on the plane)"},
           {"arms", arms},
           {"regions", reg},
           {"unreachable", rows(r.unreachable)},
           {"proven_optimal", r.proven_optimal},
           {"reach", o.reach},
           {"message", r.message},
           {"runtime_s", o.runtime_s}};
  if (r.lower_bound > 0) doc["lower_bound"] = r.lower_bound;  // makespan: a proven lower bound (= makespan when proven)
  if (std::isfinite(r.gap)) doc["gap"] = r.gap;
  if (std::isfinite(o.separation.min_m))
    doc["closest_approach"] = {{"distance_m", o.separation.min_m},
                               {"arms", {o.separation.arm_a + 1, o.separation.arm_b + 1}},
                               {"at", o.separation.at},
                               {"model", "all arms start together; tool points on straight lines between stops, each move taking its cost"}};
  json xy = json::array();
  for (const auto& f : o.problem.fruits) xy.push_back({f.x(), f.y()});
  doc["fruit_xy_m"] = xy;  // per fruit row, for plots
  if (o.reach == "disc") doc["reach_radius_m"] = o.reach_radius_m;
  if (!o.fits.empty()) {
    json fits = json::array();
    for (std::size_t a = 0; a < o.fits.size(); ++a)
      fits.push_back({{"arm", a + 1},
                      {"inner_radius_m", o.fits[a].inner_radius_m},
                      {"outer_radius_m", o.fits[a].outer_radius_m},
                      {"inner_spread_m", o.fits[a].inner_spread_m},
                      {"outer_spread_m", o.fits[a].outer_spread_m},
                      {"rays", o.fits[a].azimuths},
                      {"fruits_differing_from_ik", o.fits[a].disagreements}});
    doc["circle_fit"] = fits;
  }
  return doc;
}

}  // namespace pickopt::experiments
