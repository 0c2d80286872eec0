// pickopt plan: a joint-space picking plan (experiments/plan.hpp) from a scene file or from --robot and --fruits.
// Option parsing and printing only.
#include <fmt/format.h>

#include <limits>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/robot_io.hpp"
#include "pickopt/core/text_io.hpp"
#include "pickopt/experiments/cli.hpp"
#include "pickopt/experiments/plan.hpp"

namespace pickopt::cli {
namespace {

struct PlanArgs {
  std::string scene, robot, fruits, drop_off = "0,-0.385,0.3", approach, initial_deg, profile = "trapezoid", weights = "reference-power", regeneration = "shared-bus";
  double pre_pick_offset_m = std::numeric_limits<double>::quiet_NaN(), dwell_s = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::string> sets;
  experiments::PlanRequest request;
  bool drop_off_given = false;
  Format format = Format::Table;
};

PickScene scene_of(PlanArgs& a) {
  PickScene s;
  if (!a.scene.empty()) {
    if (!a.robot.empty() || !a.fruits.empty())
      throw InputError(option_where("--scene"), a.scene, "a scene file names its robot and fruits", "--scene FILE, or --robot and --fruits");
    s = read_pick_scene(a.scene);
  } else {
    if (a.robot.empty()) throw InputError(option_where("--robot"), "", "missing option", "--robot NAME (pickopt robots) with --fruits, or --scene FILE");
    if (a.fruits.empty()) throw InputError(option_where("--fruits"), "", "missing option", "--fruits FILE (id,x,y,z[,mass_g], metres)");
    s.source = "command line";
    s.robot = load_robot(a.robot, option_where("--robot"));
    s.fruits = read_fruits_csv(a.fruits);
    s.initial = JointVector::Zero(static_cast<Eigen::Index>(s.robot.dof()));  // Ma 4.2.1: all zeros
  }
  if (a.scene.empty() || a.drop_off_given) {
    s.drop_offs.clear();
    s.grades.clear();
    if (const auto d = parse_drop_off_text(a.drop_off, option_where("--drop-off"))) s.drop_offs.push_back({"drop-off", *d});
  }
  if (!a.approach.empty()) {
    if (a.approach == "horizontal") s.approach = Approach::Horizontal;
    else if (a.approach == "vertical-up") s.approach = Approach::VerticalUp;
    else throw InputError(option_where("--approach"), a.approach, "unknown approach" + did_you_mean(a.approach, {"horizontal", "vertical-up"}),
                          "horizontal, vertical-up");
  }
  if (!std::isnan(a.pre_pick_offset_m)) s.pre_pick_offset_m = a.pre_pick_offset_m;
  if (!std::isnan(a.dwell_s)) s.dwell_s = a.dwell_s;
  if (!a.initial_deg.empty()) s.initial = parse_joint_degrees_text(a.initial_deg, s.robot.dof(), option_where("--initial-deg"));
  return s;
}

void run_plan(PlanArgs& a, Output& out) {
  auto& q = a.request;
  q.settings.clear();
  for (const auto& s : a.sets) q.settings.push_back(parse_setting(s, option_where("--set")));
  if (a.profile == "trapezoid") q.motion.profile = energy::MotionProfile::Trapezoid;
  else if (a.profile == "s-curve") q.motion.profile = energy::MotionProfile::SCurve;
  else throw InputError(option_where("--profile"), a.profile, "unknown motion profile" + did_you_mean(a.profile, {"trapezoid", "s-curve"}),
                        "trapezoid, s-curve");
  if (a.regeneration == "shared-bus") q.energy.regeneration = energy::Regeneration::SharedBus;
  else if (a.regeneration == "per-joint") q.energy.regeneration = energy::Regeneration::PerJoint;
  else throw InputError(option_where("--regeneration"), a.regeneration, "unknown regeneration" + did_you_mean(a.regeneration, {"shared-bus", "per-joint"}),
                        "shared-bus, per-joint");
  if (a.weights == "reference-power") q.weights = energy::WeightNormalisation::ReferencePower;
  else if (a.weights == "sum") q.weights = energy::WeightNormalisation::Sum;
  else throw InputError(option_where("--weights"), a.weights, "unknown weight normalisation" + did_you_mean(a.weights, {"reference-power", "sum"}),
                        "reference-power (Ma Table 3: P / 1000 W), sum (P / sum P)");
  PickScene scene = scene_of(a);
  const auto outcome = experiments::plan_picking(scene, q);
  for (const auto& u : outcome.cycles.unreachable) out.warn(fmt::format("fruit {} (row {}) is unreachable and left out: {}", u.id, u.fruit + 1, u.reason));
  if (a.format == Format::Json) {
    out.json(experiments::plan_json(scene, outcome));
    return;
  }
  out.line(fmt::format("{} plan of {} fruits for {} ({} approach, {}), objective {}: {:.6g}{}", outcome.method, outcome.plan.visits.size(),
                       scene.robot.name, to_string(scene.approach), scene.drop_offs.empty() ? "no drop-off" : "drop-off", outcome.objective,
                       outcome.objective_value, outcome.proven_optimal ? " (proven optimal for this objective)" : ""));
  if (!outcome.plan.rounds.empty()) {
    Table r({"round", "fruit", outcome.objective == "joint-weighted" ? "weight (weight x deg)" : "value", "combinations"});
    for (const auto& w : outcome.plan.rounds)
      r.row({std::to_string(w.round), scene.fruits[outcome.cycles.cycles[w.cycle].fruit].id,
             fmt::format("{:.2f}", outcome.objective == "joint-weighted" ? w.weight * 180.0 / M_PI : w.weight), std::to_string(w.combinations)});
    out.text += r.str();
  }
  Table t({"order", "fruit", "pre-pick (deg)", "pick (deg)", "drop-off (deg)"});
  auto deg = [](const JointVector& v) {
    std::string s;
    for (Eigen::Index i = 0; i < v.size(); ++i) s += fmt::format("{}{:.1f}", i ? " " : "", v[i] * 180.0 / M_PI);
    return s;
  };
  for (std::size_t k = 0; k < outcome.plan.visits.size(); ++k) {
    const auto& v = outcome.plan.visits[k];
    const PickCycle& c = outcome.cycles.cycles[v.cycle];
    t.row({std::to_string(k + 1), scene.fruits[c.fruit].id, deg(c.pre_pick.branches[static_cast<std::size_t>(v.pre_branch)]),
           deg(c.pick.branches[static_cast<std::size_t>(v.pick_branch)]), scene.drop_offs.empty() ? "-" : deg(outcome.exit_configs[k])});
  }
  out.text += t.str();
  const auto& tt = outcome.totals;
  out.line(fmt::format("totals: distance {:.4f} m, weighted joint cost {:.2f} (weight x deg; {:.4f} in rad), motion {:.2f} s, dwell {:.1f} s, "
                       "task {:.2f} s; {} unreachable",
                       tt.distance_m, tt.weighted_joint_cost_deg, tt.weighted_joint_cost_rad, tt.motion_time_s, tt.dwell_s, tt.task_time_s,
                       outcome.cycles.unreachable.size()));
  if (tt.has_energy) out.line(fmt::format("energy: {:.4f} Wh (dynamics model)", tt.energy_wh));
  else out.line(tt.energy_note);
  if (!tt.gear_damage.empty()) {
    std::string joints;
    for (std::size_t i = 0; i < tt.gear_damage.size(); ++i) joints += fmt::format("{}{} {:.3g}", i ? ", " : "", scene.robot.joints[i].name, tt.gear_damage[i]);
    out.line("gear damage (fraction of rated life): " + joints);
  }
}

}  // namespace

void add_plan_command(CLI::App& app, Output& out) {
  auto* sub = app.add_subcommand("plan", "joint-space picking plan: order, IK branch per waypoint, weighted joint cost, motion time");
  static PlanArgs a;
  sub->add_option("--scene", a.scene, "scene YAML (robot, fruits, approach, pre_pick_offset_m, drop_off_m or drop_offs + grades, initial_deg, dwell_s)");
  sub->add_option("--robot", a.robot, "shipped robot name or robot file (without --scene)");
  sub->add_option("--fruits", a.fruits, "fruit CSV id,x,y,z[,mass_g] in metres, base frame (without --scene)");
  add_parsed_option(sub, "--drop-off", [](const std::string& t) { parse_drop_off_text(t, option_where("--drop-off")); a.drop_off = t; a.drop_off_given = true; },
                    "drop-off point x,y,z in m (tool pointing down), or none: continuous picking (Zhang's end-picker); default "
                    "0,-0.385,0.3 (Ma: 0.385 m from the base axis; the height is assumed)", "X,Y,Z|none", "0,-0.385,0.3");
  sub->add_option("--approach", a.approach, "horizontal (Ma 3.1, default) or vertical-up (Zhang Fig. 21b)");
  add_real_option(sub, "--pre-pick-offset", a.pre_pick_offset_m, 0, 10, "pre-pick distance along the approach, m (default 0.02: Ma indoors 1-3 cm)");
  add_real_option(sub, "--dwell", a.dwell_s, 0, 1e6, "end-effector time per fruit beyond the motion, s (Zhang Table 5: about 10 s)");
  sub->add_option("--initial-deg", a.initial_deg, "initial joint angles in degrees, comma-separated (default all zeros, Ma 4.2.1)");
  sub->add_option("--solver", a.request.method, "multi-weight (Ma), multi-weight+dp, exact, or a sequencing solver (pickopt solvers)")->capture_default_str();
  sub->add_option("--objective", a.request.objective, "what the plan minimises: " + fmt::format("{}", fmt::join(experiments::plan_objectives(), ", ")) + " (see pickopt objectives)")->capture_default_str();
  sub->add_option("--set", a.sets, "method option key=value (repeatable): a solver's options, or exact's max_n / max_memory_gib");
  add_seed_option(sub, "--seed", a.request.seed, "seed of a stochastic solver");
  add_real_option(sub, "--max-time", a.request.budget.max_time_s, 0, std::numeric_limits<double>::max(), "budget: wall seconds (0 = none)");
  add_integer_option(sub, "--threads", a.request.threads, 0, 1024, "threads for the cost tables (0 = every core; the plan is the same on any count)");
  add_real_option(sub, "--k", a.request.speed_ratio_k, 1, 1e6, "Ma eq. 3: the pick segment runs at the joint speed limits / k (paper: 10)");
  add_real_option(sub, "--wear-inner-factor", a.request.wear.inner_factor, 0, 1e6,
                  "inner-rotor turns per output turn for the loss ratios (0 = each joint's gear ratio; Ma Table 9 implies 1000)");
  sub->add_option("--regeneration", a.regeneration, "energy: shared-bus (braking joints feed the others; the summed power clipped at 0) or per-joint (each joint's mechanical power clipped at 0)")->capture_default_str();
  sub->add_option("--profile", a.profile, "joint velocity profile for the motion time: trapezoid or s-curve (needs jerk limits)")->capture_default_str();
  sub->add_option("--weights", a.weights, "joint weights: reference-power (Ma Table 3: P / 1000 W) or sum (P / sum P)")->capture_default_str();
  add_format_option(sub, a.format);
  sub->callback([&out] { run_plan(a, out); });
}

}  // namespace pickopt::cli
