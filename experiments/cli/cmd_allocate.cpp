// pickopt allocate: multi-arm task allocation (allocation/allocation.hpp, experiments/allocate.hpp) on Zhang's
// idealised row of arms (--arms) or a layout file (--layout). Option parsing and printing only.
#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "pickopt/core/fruits.hpp"
#include "pickopt/experiments/allocate.hpp"
#include "pickopt/experiments/cli.hpp"

namespace pickopt::cli {

void add_allocate_command(CLI::App& app, Output& out) {
  auto* sub = app.add_subcommand("allocate", "multi-arm task allocation: regions, fruits per arm, each arm's tour, the system makespan");
  static experiments::AllocateRequest q;
  static std::string fruits_path, layout_path, objective = "distance", profile = "trapezoid";
  static std::vector<std::string> sets;
  static Format format = Format::Table;
  q.row.arms_where = option_where("--arms");
  q.row.spacing_where = option_where("--spacing");
  q.row.reach_where = option_where("--reach-radius");
  q.sequencer.where = option_where("--sequencer");
  q.method_where = option_where("--method");
  q.objective_where = option_where("--objective");
  auto* layout = sub->add_option("--layout", layout_path, "multi-arm layout YAML: plane height, robot and home per arm, row or explicit bases, reach ik|circle");
  auto* arms = add_integer_option(sub, "--arms", q.row.arms, std::size_t{0}, std::size_t{1000},
                                  "idealised row: arms with bases and homes at (k S, 0) on the fruits' plane (Zhang: 2, 3, 4, 6)");
  auto* spacing = add_real_option(sub, "--spacing", q.row.spacing_m, -1e6, 1e6, "idealised row: distance between neighbouring bases, m (Zhang: 1)");
  auto* radius = add_real_option(sub, "--reach-radius", q.row.reach_radius_m, -1e6, 1e6, "idealised row: each arm reaches the disc of this radius, m (Zhang: 0.8)");
  static std::string bases_text;
  auto* bases = sub->add_option("--bases", bases_text, "idealised disc reach at these bases instead of a row: x,y;x,y;... in m (e.g. three arms on a triangle)");
  for (auto* o : {arms, spacing, radius, bases}) o->excludes(layout);
  bases->excludes(arms);
  bases->excludes(spacing);
  static std::size_t generate = 0;
  static std::uint64_t generate_seed = 2024;
  static double generate_radius = 0.8;
  auto* fruits = sub->add_option("--fruits", fruits_path, "fruit CSV id,x,y,z in metres, all on one plane (the layout's plane_height_m)");
  auto* gen = add_integer_option(sub, "--generate", generate, std::size_t{1}, std::size_t{100000},
                                 "instead of --fruits: this many fruits uniform in the union of the arms' discs (Zhang 5.3), on the layout's plane (row: z = 0.6 m)");
  add_seed_option(sub, "--generate-seed", generate_seed, "seed of --generate's fruit positions");
  add_positive_real_option(sub, "--generate-radius", generate_radius, "radius of each arm's disc for --generate, m (Zhang: 0.8)");
  fruits->excludes(gen);
  sub->add_option("--method", q.method, "allocation method: " + allocation::allocation_methods().names())->capture_default_str();
  std::string options;
  for (const auto& m : allocation::allocation_methods().list())
    for (const auto& o : m.options) options += fmt::format("{}{} {}", options.empty() ? "" : ", ", m.name, o.name);
  sub->add_option("--set", sets, "allocation method option key=value (repeatable): " + (options.empty() ? std::string("none") : options));
  sub->add_option("--objective", objective, "what each arm's tour costs: distance (on the plane, m) or time (joint motion time + dwell, s; needs --layout)")
      ->capture_default_str();
  sub->add_option("--profile", profile, "joint velocity profile of the time objective: trapezoid or s-curve")->capture_default_str();
  sub->add_option("--sequencer", q.sequencer.solver, "solver of each arm's tour beyond --exact-max-fruits fruits (pickopt solvers)")->capture_default_str();
  add_integer_option(sub, "--exact-max-fruits", q.sequencer.exact_max_fruits, std::size_t{0}, std::size_t{20},
                     "arms with at most this many fruits get a held-karp tour with a proof");
  add_seed_option(sub, "--seed", q.sequencer.seed, "seed of a stochastic sequencer");
  add_format_option(sub, format);
  sub->callback([&out] {
    q.method_settings.clear();
    for (const auto& s : sets) q.method_settings.push_back(parse_setting(s, {"command line", 0, "--set"}));
    if (objective == "distance") q.objective = experiments::AllocationObjective::Distance;
    else if (objective == "time") q.objective = experiments::AllocationObjective::Time;
    else throw InputError(option_where("--objective"), objective, "unknown objective" + did_you_mean(objective, {"distance", "time"}), "distance, time");
    if (profile == "trapezoid") q.motion.profile = energy::MotionProfile::Trapezoid;
    else if (profile == "s-curve") q.motion.profile = energy::MotionProfile::SCurve;
    else throw InputError(option_where("--profile"), profile, "unknown motion profile" + did_you_mean(profile, {"trapezoid", "s-curve"}), "trapezoid, s-curve");
    if (fruits_path.empty() && generate == 0)
      throw InputError(option_where("--fruits"), "", "no fruits", "--fruits FILE.csv, or --generate N (fruits in the arms' discs)");
    if (!layout_path.empty()) q.layout = allocation::read_layout(layout_path);
    if (!bases_text.empty()) {
      q.row.bases = experiments::parse_bases(bases_text, option_where("--bases"));
      q.row.bases_where = option_where("--bases");
    }
    if (generate > 0) {
      std::vector<Eigen::Vector2d> disc_bases = q.row.bases;
      if (q.layout) {
        for (const auto& a : q.layout->arms) disc_bases.push_back(a.base_m.head<2>());
      } else if (disc_bases.empty()) {
        if (q.row.arms < 1 || q.row.arms > allocation::kMaxArms)
          throw InputError(option_where("--arms"), std::to_string(q.row.arms), "arm count out of range", fmt::format("1 to {} arms", allocation::kMaxArms));
        for (std::size_t k = 0; k < q.row.arms; ++k) disc_bases.emplace_back(static_cast<double>(k) * q.row.spacing_m, 0);
      }
      q.fruits = allocation::generate_union_fruits(disc_bases, generate_radius, q.layout ? q.layout->plane_height_m : 0.6, generate, generate_seed);
      q.fruits_source = "--generate";
    } else {
      q.fruits = read_fruits_csv(fruits_path);
      q.fruits_source = fruits_path;
    }
    const experiments::AllocateOutcome o = experiments::run_allocate(q);
    if (format == Format::Json) {
      out.json(experiments::allocate_json(o));
      return;
    }
    const auto& r = o.result;
    const std::string unit = o.problem.cost_unit;
    Table rt({"region", "arms", "fruits"});
    for (std::size_t k = 0; k < o.regions.size(); ++k) {
      std::string names;
      for (std::size_t a = 0; a < o.problem.arms.size(); ++a)
        if (o.regions[k].arms >> a & 1u) names += (names.empty() ? "" : " ") + o.problem.arms[a].name;
      rt.row({fmt::format("P{}", k + 1), names, std::to_string(o.regions[k].fruits.size())});
    }
    out.text += rt.str();
    Table at({"arm", "task volume", fmt::format("tour ({})", unit), "length (m)", "time (s)", "order (rows)"});
    for (std::size_t a = 0; a < r.arms.size(); ++a) {
      std::string order;
      for (const auto f : r.arms[a].order) order += (order.empty() ? "" : " ") + std::to_string(f + 1);
      at.row({o.problem.arms[a].name, std::to_string(r.arms[a].order.size()), fmt::format("{:.4f}", r.arms[a].cost), fmt::format("{:.4f}", r.arms[a].length_m),
              std::isfinite(o.arm_time_s[a]) ? fmt::format("{:.3f}", o.arm_time_s[a]) : "-", order});
    }
    out.text += at.str();
    for (std::size_t a = 0; a < o.fits.size(); ++a)
      out.line(fmt::format("{}: reach circle r = {:.4f} m (inner {:.4f} m), spread {:.4f} m over {} rays; {} of {} fruits judged otherwise by IK",
                           o.problem.arms[a].name, o.fits[a].outer_radius_m, o.fits[a].inner_radius_m, std::max(o.fits[a].outer_spread_m, o.fits[a].inner_spread_m),
                           o.fits[a].azimuths, o.fits[a].disagreements, o.fits[a].fruits));
    out.line(fmt::format("{} ({} objective): makespan {:.4f} {}{}; {} unreachable{}", r.method, o.objective, r.makespan, unit,
                         r.proven_optimal ? " (proven optimal)" : "", r.unreachable.size(), r.message.empty() ? "" : "; " + r.message));
  });
}

}  // namespace pickopt::cli
