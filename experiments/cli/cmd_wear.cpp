// pickopt wear: the wear ledger (energy/wear.hpp) -- add plans' wear to it, show what each joint has used and what
// is left until a service threshold. Option parsing and printing only.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>

#include "pickopt/energy/wear.hpp"
#include "pickopt/experiments/cli.hpp"
#include "pickopt/experiments/plan.hpp"

namespace pickopt::cli {
namespace {

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

void add_wear_command(CLI::App& app, Output& out) {
  auto* sub = app.add_subcommand("wear", "joint wear ledger: add plans' rotor and gear wear, forecast the tasks and hours left");
  static std::string ledger_path;
  static std::vector<std::string> plans;
  static double threshold = 0.9;
  static Format format = Format::Table;
  add_output_option(sub, "--ledger", ledger_path, "the ledger file (JSON, created by the first --add, rewritten atomically)")->required();
  sub->add_option("--add", plans, "a plan JSON (pickopt plan --format json) whose wear is added as one task (repeatable)");
  add_real_option(sub, "--threshold", threshold, 1e-9, 1, "service threshold as a fraction of the rated life (inner, outer rotor and gear)");
  add_format_option(sub, format);
  sub->callback([&out] {
    namespace fs = std::filesystem;
    std::error_code ec;
    const bool exists = fs::exists(ledger_path, ec);
    if (!exists && plans.empty())
      throw InputError(option_where("--ledger"), ledger_path, "no such ledger", "an existing ledger, or --add PLAN.json to start one");
    energy::WearLedger ledger;
    if (exists) ledger = energy::read_wear_ledger(ledger_path);
    for (std::size_t k = 0; k < plans.size(); ++k) {
      const experiments::PlanWear w = experiments::read_plan_wear(plans[k]);
      if (k == 0 && !exists) {
        ledger.robot = w.robot;
        ledger.fingerprint = w.fingerprint;
        for (const auto& j : w.task.joints) ledger.joints.push_back(energy::JointWear{j.name});
      }
      energy::add_task(ledger, w.robot, w.fingerprint, w.task, {plans[k], 0, "robot"});
    }
    if (!plans.empty()) energy::write_wear_ledger(ledger_path, ledger, option_where("--ledger"));
    const auto f = energy::forecast(ledger, threshold, option_where("--threshold"));
    if (format == Format::Json) {
      nlohmann::json joints = nlohmann::json::array();
      for (std::size_t i = 0; i < ledger.joints.size(); ++i) {
        const auto& j = ledger.joints[i];
        joints.push_back({{"name", j.name},
                          {"outer_rotation_deg", j.outer_rotation_deg},
                          {"inner_rotation_deg", j.inner_rotation_deg},
                          {"outer_loss_ratio", j.outer_loss_ratio},
                          {"inner_loss_ratio", j.inner_loss_ratio},
                          {"gear_damage", j.gear_damage},
                          {"limiting", f[i].limiting},
                          {"tasks_left", finite_or_null(f[i].tasks_left)},
                          {"hours_left", finite_or_null(f[i].hours_left)}});
      }
      out.json({{"robot", ledger.robot},
                {"ledger", ledger_path},
                {"tasks", ledger.tasks.size()},
                {"hours", ledger.hours()},
                {"threshold", threshold},
                {"loss_ratio_unit", "fraction of the rotor's life angle (Ma et al. 2023 eq. 7)"},
                {"joints", joints}});
      return;
    }
    out.line(fmt::format("wear ledger {} of {}: {} task(s), {:.3f} h; service threshold {:.0f} % of the rated life", ledger_path, ledger.robot,
                         ledger.tasks.size(), ledger.hours(), 100 * threshold));
    Table t({"joint", "outer rotation (deg)", "inner rotation (deg)", "outer loss (%)", "inner loss (%)", "gear damage (%)", "limiting",
             "tasks left", "hours left"});
    auto left = [](double v) { return std::isfinite(v) ? fmt::format("{:.4g}", v) : std::string("-"); };
    for (std::size_t i = 0; i < ledger.joints.size(); ++i) {
      const auto& j = ledger.joints[i];
      t.row({j.name, fmt::format("{:.1f}", j.outer_rotation_deg), fmt::format("{:.1f}", j.inner_rotation_deg),
             fmt::format("{:.4g}", 100 * j.outer_loss_ratio), fmt::format("{:.4g}", 100 * j.inner_loss_ratio),
             fmt::format("{:.4g}", 100 * j.gear_damage), f[i].limiting, left(f[i].tasks_left), left(f[i].hours_left)});
    }
    out.text += t.str();
  });
}

}  // namespace pickopt::cli
