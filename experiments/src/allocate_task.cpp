// The `allocate` task (issue 12): one multi-arm allocation per run (experiments/allocate.hpp) on a layout file, an
// idealised row / set of bases with disc reach, or a row of robots with IK reach; fruits from a file or generated in
// the union of the arms' discs (Zhang 5.3). One row per run: makespan, proof, regions, volumes, per-arm costs and the
// reduction against Zhang's region greedy on the same problem.
#include <fmt/format.h>

#include <bit>
#include <cmath>

#include "pickopt/core/fruits.hpp"
#include "pickopt/core/robot_io.hpp"
#include "pickopt/core/rng.hpp"
#include "pickopt/core/text_io.hpp"
#include "pickopt/experiments/allocate.hpp"
#include "pickopt/solvers/solver.hpp"
#include "task_support.hpp"

namespace pickopt::experiments::task_support {
namespace {

using nlohmann::json;

struct AllocatePrepared final : Prepared {
  AllocateRequest request;
};

/// "R1+R3" for an arm set.
std::string arm_set_name(std::uint32_t mask) {
  std::string s;
  for (std::size_t a = 0; a < allocation::kMaxArms; ++a)
    if (mask >> a & 1u) s += fmt::format("{}R{}", s.empty() ? "" : "+", a + 1);
  return s;
}

class AllocateTask final : public Task {
 public:
  static constexpr const char* kName = "allocate";
  static constexpr const char* kSummary =
      "multi-arm task allocation (Zhang 4.1): regions, fruits per arm, per-arm tours, the system makespan, proof, and the reduction vs the region greedy";
  struct Options {
    static const OptionTable<Options>& table() {
      static const OptionTable<Options> t;
      return t;
    }
  };
  explicit AllocateTask(Options) {}

  std::string name() const override { return kName; }
  std::string method_key() const override { return "method"; }
  std::string method_kind() const override { return "allocation method"; }
  std::vector<std::string> headline_metrics() const override {
    return {"makespan", "proven", "reduction_vs_greedy_pct", "volume_spread", "unreachable", "runtime_s"};
  }
  std::vector<MethodInfo> methods() const override {
    std::vector<MethodInfo> out;
    for (const auto& m : allocation::allocation_methods().list()) out.push_back({m.name, m.summary, m.options});
    return out;
  }
  void check_method(const std::string& method, const Settings& settings, const InputError::Where& fallback) const override {
    allocation::allocation_methods().info(method, fallback);
    check_settings_at([&](const Settings& s) { allocation::allocation_methods().create(method, s); }, settings, fallback);
  }
  const ScenarioSchema& scenario() const override {
    static const ScenarioSchema schema = [] {
      const std::vector<std::string> robots{"ik", "circle"};
      std::vector<ScenarioParam> params{
          param("fruits", Type::File, "", "fruit CSV (id,x,y,z, metres, world frame), every fruit on the picking plane"),
          required(integer("generate.fruits", "", 1, 100000, "fruits uniform in the union of the arms' discs on the plane (Zhang 5.3)")),
          real("generate.radius_m", "0.8", 0, true, "radius of each arm's disc the fruits are generated in (Zhang: 0.8 m)", 100),
          integer("generate.seed", "2024", 0, 1.8e19, "scene seed (fruit positions)"),
          param("layout", Type::File, "", "a layout YAML (allocation/layout.hpp: plane, robot and home per arm, row or bases, reach); without it the keys below"),
          integer("arms", "2", 1, static_cast<double>(allocation::kMaxArms), "arms in a row at spacing_m (Zhang: 2, 3, 4, 6)"),
          real("spacing_m", "1", 0, true, "distance between neighbouring bases of the row (Zhang: 1 m)", 100),
          param("bases_m", Type::Text, "", "explicit bases x,y;x,y;... in m instead of the row (e.g. three arms on a triangle)"),
          real("plane_height_m", "0.6", -100, false, "picking plane height, world z (Zhang: 0.6 m above the vehicle)", 100),
          choice("reach", "disc", {"disc", "ik", "circle"},
                 "disc: the idealised disc of reach_radius_m with the home at the base; ik: a robot per arm, reach by IK per fruit; circle: the annulus fitted to the IK reach"),
          when(real("reach_radius_m", "0.8", 0, true, "disc reach radius (Zhang: 0.8 m)", 100), "reach", {"disc"}),
          when(param("robot", Type::Text, "aubo_i5", "every arm's robot: a shipped name or a robot YAML file"), "reach", robots),
          when(choice("approach", "vertical-up", {"vertical-up", "horizontal"}, "tool approach at the fruit (Zhang Fig. 21b: from below)"), "reach", robots),
          when(real("pre_pick_offset_m", "0.1", 0, false, "pre-pick distance along the approach", 10), "reach", robots),
          when(real("dwell_s", "0", 0, false, "end-effector time per fruit (the time objective)", 1e6), "reach", robots),
          choice("objective", "distance", {"distance", "time"}, "each arm's tour cost: distance on the plane (m), or joint motion time + dwell (s; reach ik)"),
          choice("profile", "trapezoid", {"trapezoid", "s-curve"}, "joint velocity profile of the time objective"),
          param("sequencer", Type::Text, "ls", "solver of each arm's tour beyond exact_max_fruits fruits (pickopt solvers; Zhang Table 9: random, sa)"),
          integer("exact_max_fruits", "12", 0, 20, "arms with at most this many fruits get a held-karp tour with a proof (0: the sequencer for every arm)"),
      };
      return ScenarioSchema(std::move(params), {"fruits", "generate"}, {{"fruits", "a fruit file"}, {"generate", "generated fruits"}});
    }();
    return schema;
  }

  std::shared_ptr<const Prepared> prepare(const Scenario& s, std::vector<std::string>*) const override {
    auto p = std::make_shared<AllocatePrepared>();
    AllocateRequest& q = p->request;
    const std::string reach = s.text("reach");
    if (s.has("layout")) {
      for (const char* key : {"arms", "spacing_m", "bases_m", "reach", "reach_radius_m", "robot", "approach", "pre_pick_offset_m", "dwell_s", "plane_height_m"})
        if (s.where.count(key))
          throw InputError(s.where.at(key), key, "the layout file " + s.text("layout") + " gives the arms, reach and plane itself",
                           "remove problem." + std::string(key) + ", or remove problem.layout");
      q.layout = allocation::read_layout(s.text("layout"));
    }
    if (s.where.count("bases_m") && (s.where.count("arms") || s.where.count("spacing_m")))
      throw InputError(s.where.at("bases_m"), s.text("bases_m"), "give bases_m or arms + spacing_m, not both", "one arrangement");
    std::vector<Eigen::Vector2d> bases;
    if (!q.layout) {
      if (s.has("bases_m") && !s.text("bases_m").empty()) bases = parse_bases(s.text("bases_m"), s.where_of("bases_m"));
      else
        for (std::size_t k = 0; k < s.count("arms"); ++k) bases.emplace_back(static_cast<double>(k) * s.real("spacing_m"), 0);
      if (reach == "disc") {
        q.row.bases = bases;
        q.row.reach_radius_m = s.real("reach_radius_m");
        q.row.bases_where = s.where_of(s.has("bases_m") && !s.text("bases_m").empty() ? "bases_m" : "spacing_m");
        q.row.reach_where = s.where_of("reach_radius_m");
      } else {
        allocation::Layout l;
        l.source = s.at.file;
        l.plane_height_m = s.real("plane_height_m");
        l.approach = s.text("approach") == "horizontal" ? Approach::Horizontal : Approach::VerticalUp;
        l.pre_pick_offset_m = s.real("pre_pick_offset_m");
        l.dwell_s = s.real("dwell_s");
        l.reach = reach == "ik" ? allocation::ReachModel::Ik : allocation::ReachModel::Circle;
        const RobotModel robot = load_robot(s.text("robot"), s.where_of("robot"));
        const JointVector home = JointVector::Zero(static_cast<Eigen::Index>(robot.dof()));
        if (!within_limits(robot, home))
          throw InputError(s.where_of("robot"), s.text("robot"), "its all-zero home lies outside the joint limits", "a robot whose zeros are inside its limits, or a layout file with home_deg");
        for (std::size_t k = 0; k < bases.size(); ++k)
          l.arms.push_back({fmt::format("arm{}", k + 1), Eigen::Vector3d(bases[k].x(), bases[k].y(), 0), 0, robot, home,
                            s.where_of(s.has("bases_m") && !s.text("bases_m").empty() ? "bases_m" : "spacing_m")});
        allocation::check_layout(l);
        q.layout = std::move(l);
      }
    } else {
      for (const auto& a : q.layout->arms) bases.push_back(a.base_m.head<2>());
    }
    if (s.source == "fruits") {
      q.fruits = read_fruits_csv(s.text("fruits"));
      q.fruits_source = s.text("fruits");
    } else {
      const double h = q.layout ? q.layout->plane_height_m : s.real("plane_height_m");
      q.fruits = allocation::generate_union_fruits(bases, s.real("generate.radius_m"), h, s.count("generate.fruits"), s.count("generate.seed"));
      q.fruits_source = s.where_of("generate.fruits").file;
    }
    if (s.text("objective") == "time") {
      q.objective = AllocationObjective::Time;
      q.objective_where = s.where_of("objective");
      if (!q.layout)
        throw InputError(s.where_of("objective"), "time", "the disc reach has no robots to time", "problem.reach: ik (a robot per arm) or a layout file");
    }
    q.motion.profile = s.text("profile") == "s-curve" ? energy::MotionProfile::SCurve : energy::MotionProfile::Trapezoid;
    q.sequencer.solver = s.text("sequencer");
    q.sequencer.where = s.where_of("sequencer");
    solvers::SolverRegistry::builtin().info(q.sequencer.solver, q.sequencer.where);
    q.sequencer.exact_max_fruits = s.count("exact_max_fruits");
    return p;
  }

  std::optional<json> execute(const Prepared& prepared, const RunRequest& r) const override {
    AllocateRequest q = static_cast<const AllocatePrepared&>(prepared).request;
    q.method = r.config["method"].get<std::string>();
    q.method_settings = r.settings;
    Rng rng = Rng::for_run(r.seed, r.stream);
    q.sequencer.seed = rng.next_u64();
    q.sequencer.budget.cancel = r.cancel;
    const AllocateOutcome o = run_allocate(q);
    if (r.cancel && r.cancel->load()) return std::nullopt;
    const auto& res = o.result;
    json row{{"status", "ok"},
             {"makespan", res.makespan},
             {"makespan_unit", o.problem.cost_unit},
             {"objective", o.objective},
             {"proven_optimal", res.proven_optimal},
             {"proven", res.proven_optimal ? 1 : 0},  // a number, so a report's mean is the share proven
             {"fruits", o.problem.fruits.size()},
             {"unreachable", res.unreachable.size()},
             {"arms", o.problem.arms.size()}};
    std::size_t shared = 0, lo = o.problem.fruits.size(), hi = 0;
    for (const auto& g : o.regions)
      if (std::popcount(g.arms) > 1) shared += g.fruits.size();
    row["shared_fruits"] = shared;
    // region columns by arm set (Zhang's P1..Pb); with up to 3 arms every set is listed, empty ones as 0
    std::map<std::uint32_t, std::size_t> counts;
    if (o.problem.arms.size() <= 3)
      for (std::uint32_t m = 1; m < (1u << o.problem.arms.size()); ++m) counts[m] = 0;
    for (const auto& g : o.regions) counts[g.arms] = g.fruits.size();
    for (const auto& [mask, n] : counts) row["region." + arm_set_name(mask)] = n;
    for (std::size_t a = 0; a < res.arms.size(); ++a) {
      const std::string arm = fmt::format("R{}", a + 1);
      row["volume." + arm] = res.arms[a].order.size();
      row["cost." + arm] = res.arms[a].cost;
      if (std::isfinite(o.arm_time_s[a])) row["time_s." + arm] = o.arm_time_s[a];
      lo = std::min(lo, res.arms[a].order.size());
      hi = std::max(hi, res.arms[a].order.size());
    }
    row["volume_spread"] = hi - lo;
    if (std::isfinite(o.separation.min_m)) row["closest_approach_m"] = o.separation.min_m;
    // the same problem by the region greedy (Zhang 4.1), the reference of the anchor
    double greedy = res.makespan;
    if (q.method != "zhang-greedy") {
      AllocateRequest g = q;
      g.method = "zhang-greedy";
      g.method_settings.clear();
      greedy = run_allocate(g).result.makespan;
    }
    row["greedy_makespan"] = greedy;
    row["reduction_vs_greedy_pct"] = greedy > 0 ? 100.0 * (greedy - res.makespan) / greedy : 0.0;
    if (res.lower_bound > 0) row["lower_bound"] = res.lower_bound;
    if (std::isfinite(res.gap)) row["gap_to_lower_bound"] = res.gap;
    if (!res.message.empty()) row["message"] = res.message;
    row["runtime_s"] = o.runtime_s;
    return row;
  }
};

}  // namespace

void add_allocate_task(TaskRegistry& registry) { registry.add<AllocateTask>(); }

}  // namespace pickopt::experiments::task_support
