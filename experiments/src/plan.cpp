// Joint-space picking plans end to end (plan.hpp).
#include "pickopt/experiments/plan.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <thread>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/text_io.hpp"
#include "pickopt/experiments/cost_models.hpp"

namespace pickopt::experiments {
namespace {

using nlohmann::json;
constexpr double kDeg = 180.0 / M_PI;
constexpr const char* kGearModel =
    "Harmonic Drive rating rule: integral |n_in| |tau|^3 dt / (L_n n_N T_N^3), tau from the dynamics model, "
    "T_N = rotor.rated_torque_nm, n_N = rotor.inner_rated_speed_rpm, L_n = rotor.life_h (fraction of the rated life)";

bool own_method(const std::string& m) { return m == "multi-weight" || m == "multi-weight+dp" || m == "exact"; }

solvers::ExactPlanOptions exact_options(const Settings& settings) {
  solvers::ExactPlanOptions o;
  exact_plan_options_table().apply(o, settings);
  return o;
}

struct Segmenter {
  const PickScene& scene;
  Eigen::VectorXd weights;
  energy::MotionOptions approach, pick;

  double time(const JointVector& a, const JointVector& b, solvers::Segment kind) const {
    return energy::segment_time(scene.robot, a, b, kind == solvers::Segment::Pick ? pick : approach).time_s;
  }
  double distance(const JointVector& a, const JointVector& b) const {
    return (fk(scene.robot, a).translation() - fk(scene.robot, b).translation()).norm();
  }
};

PlanTotals totals_of(const PickScene& scene, const PickCycles& cycles, const solvers::JointPlanProblem& p, const solvers::JointPlan& plan,
                     const Segmenter& seg, const energy::WearOptions& wear_options, const energy::EnergyOptions& energy_options) {
  PlanTotals t;
  std::unique_ptr<energy::EnergyModel> model;  // the energy totals, when the robot description allows them
  try {
    model = energy::make_energy_model("dynamics", scene.robot, energy_options);
    t.has_energy = true;
  } catch (const InputError& e) {
    t.energy_note = std::string("no energy: ") + e.what();
  }
  std::optional<energy::GearDamageModel> gear;  // load-aware gear damage from the same torques
  if (!model) {
    t.gear_note = "none: the gear damage needs the dynamics model's torques (" + t.energy_note + ")";
  } else {
    try {
      gear.emplace(scene.robot, wear_options);
      t.gear_damage = std::vector<double>(scene.robot.dof(), 0.0);
    } catch (const InputError& e) {
      t.gear_note = std::string("none: ") + e.what();
    }
  }
  JointVector at = scene.initial;
  double fruit_j = 0, fruit_damage = 0;
  std::vector<SegmentTotals> segments;
  auto add_energy = [&](const char* kind, const energy::MoveEnergy& e) {
    fruit_j += e.energy_j;
    t.mech_positive_j += e.positive_mechanical_work_j;
    t.current_sq_a2s += e.current_sq_a2s;
    SegmentTotals st{kind, e.duration_s, e.energy_j, 0};
    if (gear) {
      const JointVector d = gear->damage(e.cubic_load);
      for (Eigen::Index i = 0; i < d.size(); ++i) t.gear_damage[static_cast<std::size_t>(i)] += d[i];
      st.gear_damage = d.sum();
      fruit_damage += st.gear_damage;
    }
    segments.push_back(st);
  };
  auto add = [&](const JointVector& to, solvers::Segment kind) {
    t.distance_m += seg.distance(at, to);
    t.weighted_joint_cost_rad += weighted_joint_distance(at, to, seg.weights);
    t.motion_time_s += seg.time(at, to, kind);
    t.rotation_rad += (to - at).cwiseAbs().sum();
    if (model) {
      const char* name = kind == solvers::Segment::Pick ? "pick" : kind == solvers::Segment::Approach ? "approach" : "drop_off";
      add_energy(name, model->move(at, to, kind == solvers::Segment::Pick ? seg.pick : seg.approach));
      if (kind == solvers::Segment::Pick && scene.dwell_s > 0) add_energy("dwell", model->hold(to, scene.dwell_s));
    }
    at = to;
  };
  for (const auto& v : plan.visits) {
    const PickCycle& c = cycles.cycles[v.cycle];
    fruit_j = 0;
    fruit_damage = 0;
    segments.clear();
    add(c.pre_pick.branches[static_cast<std::size_t>(v.pre_branch)], solvers::Segment::Approach);
    add(c.pick.branches[static_cast<std::size_t>(v.pick_branch)], solvers::Segment::Pick);
    if (!cycles.drop_offs.empty()) add(p.state_config(v.exit_state), solvers::Segment::DropOff);
    if (model) {
      t.fruit_energy_wh.push_back(fruit_j / 3600.0);
      t.energy_wh += fruit_j / 3600.0;
      t.fruit_segments.push_back(segments);
    }
    if (gear) t.fruit_gear_damage.push_back(fruit_damage);
  }
  t.weighted_joint_cost_deg = t.weighted_joint_cost_rad * kDeg;
  t.dwell_s = scene.dwell_s * static_cast<double>(plan.visits.size());
  t.task_time_s = t.motion_time_s + t.dwell_s;
  return t;
}

json angles(const JointVector& q, double scale) {
  json a = json::array();
  for (Eigen::Index i = 0; i < q.size(); ++i) a.push_back(q[i] * scale);
  return a;
}

}  // namespace

const OptionTable<solvers::ExactPlanOptions>& exact_plan_options_table() {
  using T = OptionTable<solvers::ExactPlanOptions>;
  static const T t = T()
                         .integer("max_n", &solvers::ExactPlanOptions::max_n, 1, 30, "largest number of reachable fruits (2^n x states values)")
                         .real("max_memory_gib", &solvers::ExactPlanOptions::max_memory_gib, T::open(0), T::closed(1e6),
                               "largest table, GiB");
  return t;
}

std::vector<MethodInfo> plan_method_infos() {
  std::vector<MethodInfo> m{{"multi-weight", "Ma et al. 2023 4.2: the fruit with the smallest weighted value over all branch combinations, round by round", {}},
                            {"multi-weight+dp", "multi-weight's order with the exact IK branches (dynamic programming over the order)", {}},
                            {"exact", "order and branches by dynamic programming over fruit subsets x arm states: proven optimal", exact_plan_options_table().describe()}};
  for (const auto& s : solvers::SolverRegistry::builtin().list())
    if (s.capabilities.asymmetric)  // the plan's pairwise costs are asymmetric
      m.push_back({s.name, s.summary + " (on the plan's pairwise relaxation, re-scored with the exact branches)", s.options});
  return m;
}

const std::vector<std::string>& plan_objectives() {
  static const std::vector<std::string> o = cost_model_names(false, true);
  return o;
}

std::vector<std::string> plan_methods() {
  std::vector<std::string> m;
  for (const auto& info : plan_method_infos()) m.push_back(info.name);
  return m;
}

void check_plan_request(const PickScene& scene, const PlanRequest& q) {
  joint_cost_model(q.objective, q.objective_where);
  const auto methods = plan_methods();
  if (std::find(methods.begin(), methods.end(), q.method) == methods.end())
    throw InputError(q.method_where, q.method, "unknown plan method" + did_you_mean(q.method, methods), fmt::format("{}", fmt::join(methods, ", ")));
  if (q.method == "exact") exact_options(q.settings);
  else if (!own_method(q.method)) solvers::SolverRegistry::builtin().create(q.method, q.settings, q.method_where);
  else if (!q.settings.empty()) throw InputError(q.settings.front().where, q.settings.front().key, q.method + " has no options", "no --set");
  energy::validate(q.motion);
  energy::pick_segment_options(q.motion, q.speed_ratio_k, q.k_where);
  energy::rated_power_weights(scene.robot, q.weights);
  // the totals report the motion time whatever the objective: every joint's limits must be usable
  const JointVector z = JointVector::Zero(static_cast<Eigen::Index>(scene.robot.dof()));
  energy::segment_time(scene.robot, z, JointVector::Constant(z.size(), 0.1), q.motion);
  // the objective's own needs (inertials for energy, rated torques for wear), before any IK
  joint_cost_model(q.objective, q.objective_where)
      .joints({&scene.robot, energy::rated_power_weights(scene.robot, q.weights), q.motion,
               energy::pick_segment_options(q.motion, q.speed_ratio_k, q.k_where), scene.dwell_s, q.wear, q.energy});
}

PlanOutcome plan_picking(const PickScene& scene, const PlanRequest& q) {
  check_plan_request(scene, q);
  const auto t0 = std::chrono::steady_clock::now();
  PlanOutcome out;
  out.method = q.method;
  out.objective = q.objective;
  out.energy_options = q.energy;
  out.cycles = build_pick_cycles(scene);
  if (out.cycles.cycles.empty()) {
    std::string why;
    for (const auto& u : out.cycles.unreachable) why += (why.empty() ? "" : "; ") + ("fruit " + u.id + ": " + u.reason);
    throw InfeasibleError(fmt::format("{}: no fruit is reachable by {} ({})", scene.source, scene.robot.name, why));
  }
  const Segmenter seg{scene, energy::rated_power_weights(scene.robot, q.weights), q.motion,
                      energy::pick_segment_options(q.motion, q.speed_ratio_k, q.k_where)};
  const JointCostContext context{&scene.robot, seg.weights, seg.approach, seg.pick, scene.dwell_s, q.wear, q.energy};
  const CostModelInfo& objective = joint_cost_model(q.objective, q.objective_where);
  const int threads = q.threads > 0 ? q.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  auto problem = std::make_shared<const solvers::JointPlanProblem>(out.cycles, scene.initial,
                                                                   [&objective, &context] { return objective.joints(context); }, threads);
  if (q.method == "multi-weight") {
    out.plan = solvers::multi_weight(*problem);
    out.termination = "completed";
  } else if (q.method == "multi-weight+dp") {
    const auto greedy = solvers::multi_weight(*problem);
    out.plan = solvers::branch_dp(*problem, greedy.order());
    out.plan.rounds = greedy.rounds;
    out.plan.evaluations += greedy.evaluations;
    out.termination = "completed";
  } else if (q.method == "exact") {
    out.plan = solvers::exact_plan(*problem, q.budget, exact_options(q.settings));
    out.termination = out.plan.proven_optimal ? "proven_optimal" : "max_time";
  } else {
    std::vector<std::string> ids;
    for (const auto& f : scene.fruits) ids.push_back(f.id);
    const SequencingProblem sp = solvers::joint_plan_sequencing_problem(problem, ids);
    const solvers::SolverResult r =
        solvers::run_solver(solvers::SolverRegistry::builtin(), q.method, q.settings, sp, q.budget, q.seed, q.stream, q.method_where);
    if (r.termination == solvers::Termination::Failed) throw InfeasibleError(q.method + " failed on the plan: " + r.message);
    out.plan = solvers::plan_from_route(*problem, r.order);
    out.plan.proven_optimal = r.proven_optimal;
    out.plan.lower_bound = r.lower_bound;
    out.plan.evaluations += r.evaluations;
    out.plan.message = r.message;
    out.termination = solvers::to_string(r.termination);
  }
  out.proven_optimal = out.plan.proven_optimal;
  out.objective_value = out.plan.cost;
  out.lower_bound = out.plan.lower_bound;
  out.evaluations = out.plan.evaluations;
  out.message = out.plan.message;
  out.totals = totals_of(scene, out.cycles, *problem, out.plan, seg, q.wear, q.energy);
  for (const auto& v : out.plan.visits) out.exit_configs.push_back(problem->state_config(v.exit_state));
  out.path.push_back(scene.initial);
  for (std::size_t k = 0; k < out.plan.visits.size(); ++k) {
    const auto& v = out.plan.visits[k];
    const PickCycle& c = out.cycles.cycles[v.cycle];
    out.path.push_back(c.pre_pick.branches[static_cast<std::size_t>(v.pre_branch)]);
    out.path.push_back(c.pick.branches[static_cast<std::size_t>(v.pick_branch)]);
    if (!out.cycles.drop_offs.empty()) out.path.push_back(out.exit_configs[k]);
  }
  out.wear = energy::rotation_wear(scene.robot, out.path, q.wear);  // Ma et al. 2023 eq. 7
  for (std::size_t i = 0; i < out.totals.gear_damage.size() && i < out.wear.size(); ++i) out.wear[i].gear_damage = out.totals.gear_damage[i];
  out.wear_fingerprint = energy::wear_fingerprint(scene.robot, q.wear);
  out.runtime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

json plan_json(const PickScene& scene, const PlanOutcome& o) {
  json order = json::array(), fruits = json::array();
  for (const auto& v : o.plan.visits) {
    const PickCycle& c = o.cycles.cycles[v.cycle];
    order.push_back(c.fruit + 1);  // 1-based row of the fruit file
    const JointVector& pre = c.pre_pick.branches[static_cast<std::size_t>(v.pre_branch)];
    const JointVector& pick = c.pick.branches[static_cast<std::size_t>(v.pick_branch)];
    json wp{{"pre_pick", angles(pre, 1)}, {"pick", angles(pick, 1)}};
    json deg{{"pre_pick", angles(pre, kDeg)}, {"pick", angles(pick, kDeg)}};
    if (!o.cycles.drop_offs.empty()) {
      const JointVector& q = o.exit_configs.at(fruits.size());
      wp["drop_off"] = angles(q, 1);
      deg["drop_off"] = angles(q, kDeg);
    } else {
      wp["drop_off"] = json::array();  // continuous picking: the fruit leaves through the end-effector
      deg["drop_off"] = json::array();
    }
    json f{{"id", scene.fruits[c.fruit].id},
           {"row", c.fruit + 1},
           {"waypoints", wp},
           {"waypoints_deg", deg},
           {"branches", {{"pre_pick", v.pre_branch}, {"pick", v.pick_branch}}},
           {"cost", v.cost}};
    if (scene.fruits[c.fruit].mass_g > 0) f["mass_g"] = scene.fruits[c.fruit].mass_g;
    if (!scene.drop_offs.empty()) f["drop_off"] = scene.drop_offs[c.drop_off].name;
    if (o.totals.has_energy) f["energy_wh"] = o.totals.fruit_energy_wh.at(fruits.size());
    if (!o.totals.gear_damage.empty()) f["gear_damage"] = o.totals.fruit_gear_damage.at(fruits.size());  // summed over the joints
    if (o.totals.has_energy) {  // each move (and the dwell) as the dynamics model prices it: pickopt plot energy
      json segs = json::array();
      for (const auto& st : o.totals.fruit_segments.at(fruits.size())) {
        json x{{"kind", st.kind}, {"time_s", st.time_s}, {"energy_j", st.energy_j}, {"energy_wh", st.energy_j / 3600.0}};
        if (!o.totals.gear_damage.empty()) x["gear_damage"] = st.gear_damage;
        segs.push_back(x);
      }
      f["segments"] = segs;
    }
    fruits.push_back(f);
  }
  json unreachable = json::array();
  for (const auto& u : o.cycles.unreachable) unreachable.push_back({{"id", u.id}, {"row", u.fruit + 1}, {"reason", u.reason}});
  json j{{"solver", o.method},
         {"objective", o.objective},
         {"objective_value", o.objective_value},
         {"order", order},
         {"fruits", fruits},
         {"totals",
          {{"distance_m", o.totals.distance_m},
           {"weighted_joint_cost", o.totals.weighted_joint_cost_deg},
           {"weighted_joint_cost_unit", "weight x degrees (Ma et al. 2023 Tables 4-6)"},
           {"weighted_joint_cost_rad", o.totals.weighted_joint_cost_rad},
           {"motion_time_s", o.totals.motion_time_s},
           {"dwell_s", o.totals.dwell_s},
           {"task_time_s", o.totals.task_time_s}}},
         {"unreachable", unreachable},
         {"proven_optimal", o.proven_optimal},
         {"proven_for", o.proven_optimal ? o.objective : ""},
         {"robot", scene.robot.name},
         {"approach", to_string(scene.approach)},
         {"runtime_s", o.runtime_s},
         {"evaluations", o.evaluations},
         {"termination", o.termination}};
  if (std::isfinite(o.lower_bound)) j["lower_bound"] = o.lower_bound;
  if (!o.message.empty()) j["message"] = o.message;
  if (o.totals.has_energy) {
    j["totals"]["energy_wh"] = o.totals.energy_wh;
    j["totals"]["energy_model"] = std::string("dynamics: rigid-body inverse dynamics (recursive Newton-Euler), copper loss, idle power, ") +
                                  (o.energy_options.regeneration == energy::Regeneration::SharedBus ? "shared-bus regeneration" : "per-joint clipping (no regeneration)");
  } else {
    j["totals"]["energy_model"] = o.totals.energy_note;
  }
  if (o.totals.has_energy)  // what pickopt energy fit --runs reads from a plan column
    j["totals"]["fit_quantities"] = {{"mech_positive_j", o.totals.mech_positive_j},
                                     {"copper_a2s", o.totals.current_sq_a2s},
                                     {"rotation_rad", o.totals.rotation_rad},
                                     {"task_time_s", o.totals.task_time_s}};
  if (!o.totals.gear_damage.empty()) {
    double sum = 0;
    for (const double d : o.totals.gear_damage) sum += d;
    j["totals"]["gear_damage"] = sum;  // life used, summed over the joints (per joint: wear.joints)
  }
  json wear = json::array();
  for (const auto& w : o.wear)
    wear.push_back({{"name", w.name},
                    {"outer_rotation_deg", w.outer_rotation_deg},
                    {"inner_rotation_deg", w.inner_rotation_deg},
                    {"outer_loss_ratio", w.outer_loss_ratio},
                    {"inner_loss_ratio", w.inner_loss_ratio},
                    {"gear_damage", w.gear_damage}});
  j["wear"] = {{"fingerprint", o.wear_fingerprint},
               {"loss_ratio_unit", "fraction of the rotor's life angle (Ma et al. 2023 eq. 7; Table 9 prints percent)"},
               {"gear_damage_model", o.totals.gear_damage.empty() ? o.totals.gear_note : kGearModel},
               {"joints", wear}};
  if (!o.plan.rounds.empty()) {
    json rounds = json::array();
    const bool weighted = o.objective == "joint-weighted";
    for (const auto& r : o.plan.rounds)
      rounds.push_back({{"round", r.round},
                        {"fruit", scene.fruits[o.cycles.cycles[r.cycle].fruit].id},
                        {"row", o.cycles.cycles[r.cycle].fruit + 1},
                        {"weight", weighted ? r.weight * kDeg : r.weight},
                        {"combinations", r.combinations}});
    j["rounds"] = rounds;
    j["rounds_unit"] = weighted ? "weight x degrees (Ma Tables 4-6)" : joint_cost_model(o.objective, {}).unit;
  }
  return j;
}

PlanWear read_plan_wear(const std::string& path) {
  const std::string text = read_text_file(path, "picking plan", "the output of pickopt plan --format json");
  check_nesting_depth(text, path);
  const json j = json::parse(text, nullptr, false);
  const std::string allowed = "the output of pickopt plan --format json (with its wear block)";
  auto fail = [&](const std::string& key, const std::string& what) -> void { throw InputError({path, 0, key}, "", what, allowed); };
  if (j.is_discarded() || !j.is_object()) fail("", "not a JSON object");
  auto text_at = [&](const json& o, const char* key, const std::string& at) {
    if (!o.is_object() || !o.contains(key) || !o[key].is_string()) fail(at + key, "missing or not a string");
    return o[key].get<std::string>();
  };
  auto number_at = [&](const json& o, const char* key, const std::string& at) {
    if (!o.is_object() || !o.contains(key) || !o[key].is_number() || !std::isfinite(o[key].get<double>()) || o[key].get<double>() < 0)
      fail(at + key, "missing or not a finite number >= 0");
    return o[key].get<double>();
  };
  PlanWear w;
  w.source = path;
  w.robot = text_at(j, "robot", "");
  if (!j.contains("wear") || !j["wear"].is_object()) fail("wear", "missing (a plan written before pickopt had wear)");
  const json& b = j["wear"];
  w.fingerprint = text_at(b, "fingerprint", "wear.");
  if (!j.contains("totals")) fail("totals", "missing");
  w.task.source = path;
  w.task.task_time_s = number_at(j["totals"], "task_time_s", "totals.");
  if (!b.contains("joints") || !b["joints"].is_array() || b["joints"].empty() || b["joints"].size() > static_cast<std::size_t>(kMaxJoints))
    fail("wear.joints", "not a list of 1 to 12 joints");
  for (std::size_t i = 0; i < b["joints"].size(); ++i) {
    const json& x = b["joints"][i];
    const std::string at = fmt::format("wear.joints[{}].", i);
    energy::JointWear jw;
    jw.name = text_at(x, "name", at);
    jw.outer_rotation_deg = number_at(x, "outer_rotation_deg", at);
    jw.inner_rotation_deg = number_at(x, "inner_rotation_deg", at);
    jw.outer_loss_ratio = number_at(x, "outer_loss_ratio", at);
    jw.inner_loss_ratio = number_at(x, "inner_loss_ratio", at);
    jw.gear_damage = number_at(x, "gear_damage", at);
    w.task.joints.push_back(jw);
  }
  return w;
}

void fill_runs_from_plans(std::vector<energy::MeasuredRun>& runs, const std::string& runs_source) {
  for (auto& r : runs) {
    if (r.plan.empty()) continue;
    try {
      const std::string text = read_text_file(r.plan, "picking plan", "the output of pickopt plan --format json");
      check_nesting_depth(text, r.plan);
      const json j = json::parse(text, nullptr, false);
      const std::string allowed = "the output of pickopt plan --format json for a robot with inertials (totals.fit_quantities)";
      if (j.is_discarded() || !j.is_object() || !j.contains("totals") || !j["totals"].is_object())
        throw InputError({r.plan, 0, "totals"}, "", "not a plan JSON", allowed);
      if (!j["totals"].contains("fit_quantities") || !j["totals"]["fit_quantities"].is_object())
        throw InputError({r.plan, 0, "totals.fit_quantities"}, "", "missing (a plan of a robot without inertials, or of an older pickopt)", allowed);
      const json& q = j["totals"]["fit_quantities"];
      auto value = [&](const char* key) {
        if (!q.contains(key) || !q[key].is_number() || !std::isfinite(q[key].get<double>()) || q[key].get<double>() < 0)
          throw InputError({r.plan, 0, std::string("totals.fit_quantities.") + key}, q.contains(key) ? printable(q[key].dump(), 40) : "",
                           "missing or not a finite number >= 0", allowed);
        return q[key].get<double>();
      };
      r.mech_positive_j = value("mech_positive_j");
      const double copper = value("copper_a2s");
      if (std::isnan(r.copper_a2s)) r.copper_a2s = copper;  // a measured current log, when given, wins over the model's
      r.rotation_rad = value("rotation_rad");
    } catch (const InputError& e) {
      throw InputError({runs_source, r.line, "plan"}, r.plan, std::string("run ") + r.id + ": " + e.what(), "a plan JSON written by pickopt plan --format json");
    }
  }
}

}  // namespace pickopt::experiments
