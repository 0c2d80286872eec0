// pickopt allocate: multi-arm task allocation (allocation/allocation.hpp) on Zhang's idealised row of arms.
// Option parsing and printing only.
#include <fmt/format.h>

#include <bit>
#include <limits>

#include "pickopt/allocation/allocation.hpp"
#include "pickopt/core/fruits.hpp"
#include "pickopt/experiments/cli.hpp"

namespace pickopt::cli {
namespace {

nlohmann::json rows(const std::vector<std::size_t>& fruits) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto f : fruits) a.push_back(f + 1);  // 1-based rows of the fruit file
  return a;
}

nlohmann::json arm_numbers(std::uint32_t mask) {
  nlohmann::json a = nlohmann::json::array();
  for (std::size_t k = 0; k < allocation::kMaxArms; ++k)
    if (mask >> k & 1u) a.push_back(k + 1);
  return a;
}

}  // namespace

void add_allocate_command(CLI::App& app, Output& out) {
  auto* sub = app.add_subcommand("allocate", "multi-arm task allocation: regions, fruits per arm, each arm's tour, the system makespan");
  static allocation::RowLayout layout;
  static std::string fruits_path, method = "makespan";
  static std::vector<std::string> sets;
  static allocation::Sequencer seq;
  static Format format = Format::Table;
  layout.arms_where = option_where("--arms");
  layout.spacing_where = option_where("--spacing");
  layout.reach_where = option_where("--reach-radius");
  seq.where = option_where("--sequencer");
  add_integer_option(sub, "--arms", layout.arms, std::size_t{0}, std::size_t{1000},
                     "arms in a row, bases and homes at (k S, 0) on the fruits' plane (Zhang: 2, 3, 4, 6)");
  add_real_option(sub, "--spacing", layout.spacing_m, -1e6, 1e6, "distance between neighbouring bases, m (Zhang: 1)");
  add_real_option(sub, "--reach-radius", layout.reach_radius_m, -1e6, 1e6, "each arm reaches the disc of this radius around its base, m (Zhang: 0.8)");
  sub->add_option("--fruits", fruits_path, "fruit CSV id,x,y,z in metres, all on one plane (x, y used)")->required();
  sub->add_option("--method", method, "allocation method: " + allocation::allocation_methods().names())->capture_default_str();
  sub->add_option("--set", sets, "allocation method option key=value (repeatable; makespan: max_shared, max_arm_fruits, max_time_s)");
  sub->add_option("--sequencer", seq.solver, "solver of each arm's tour beyond exact_max_fruits fruits (pickopt solvers)")->capture_default_str();
  add_integer_option(sub, "--exact-max-fruits", seq.exact_max_fruits, std::size_t{0}, std::size_t{20},
                     "arms with at most this many fruits get a held-karp tour with a proof");
  add_seed_option(sub, "--seed", seq.seed, "seed of a stochastic sequencer");
  add_format_option(sub, format);
  sub->callback([&out] {
    Settings settings;
    for (const auto& s : sets) settings.push_back(parse_setting(s, {"command line", 0, "--set"}));
    const auto m = allocation::allocation_methods().create(method, settings, option_where("--method"));
    const allocation::AllocationProblem p = allocation::row_problem(layout, read_fruits_csv(fruits_path), fruits_path);
    const allocation::AllocationResult r = m->allocate(p, seq);
    const auto regions = allocation::regions(p);
    if (format == Format::Json) {
      nlohmann::json arms = nlohmann::json::array(), reg = nlohmann::json::array();
      for (std::size_t a = 0; a < r.arms.size(); ++a) {
        std::vector<std::size_t> fruits = r.arms[a].order;
        std::sort(fruits.begin(), fruits.end());
        arms.push_back({{"arm", a + 1},
                        {"fruits", rows(fruits)},
                        {"order", rows(r.arms[a].order)},
                        {"length", r.arms[a].length_m}, {"cost", r.arms[a].cost},
                        {"task_volume", fruits.size()},
                        {"tour_proven_optimal", r.arms[a].proven_optimal}});
      }
      for (const auto& g : regions) reg.push_back({{"arms", arm_numbers(g.arms)}, {"fruits", g.fruits.size()}, {"rows", rows(g.fruits)}});
      out.json({{"method", r.method},
                {"makespan", r.makespan},
                {"makespan_unit", "m (the longest arm's closed tour on the plane)"},
                {"arms", arms},
                {"regions", reg},
                {"unreachable", rows(r.unreachable)},
                {"proven_optimal", r.proven_optimal},
                {"message", r.message}});
      return;
    }
    Table rt({"region", "arms", "fruits"});
    for (std::size_t k = 0; k < regions.size(); ++k) rt.row({fmt::format("P{}", k + 1), arm_numbers(regions[k].arms).dump(), std::to_string(regions[k].fruits.size())});
    out.text += rt.str();
    Table at({"arm", "task volume", "tour (m)", "order (rows)"});
    for (std::size_t a = 0; a < r.arms.size(); ++a)
      at.row({std::to_string(a + 1), std::to_string(r.arms[a].order.size()), fmt::format("{:.4f}", r.arms[a].length_m), rows(r.arms[a].order).dump()});
    out.text += at.str();
    out.line(fmt::format("{}: makespan {:.4f} m{}; {} unreachable{}", r.method, r.makespan, r.proven_optimal ? " (proven optimal)" : "",
                         r.unreachable.size(), r.message.empty() ? "" : "; " + r.message));
  });
}

}  // namespace pickopt::cli
