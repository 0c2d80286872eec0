// pickopt energy fit: energy-model coefficients from measured runs (energy/energy_fit.hpp). Option parsing and
// printing only.
#include <fmt/format.h>

#include "pickopt/core/text_io.hpp"
#include "pickopt/energy/energy_fit.hpp"
#include "pickopt/experiments/cli.hpp"
#include "pickopt/experiments/plan.hpp"

namespace pickopt::cli {

void add_energy_command(CLI::App& app, Output& out) {
  auto* energy = app.add_subcommand("energy", "energy models: fit their coefficients to measured runs");
  energy->require_subcommand(1);
  auto* fit = energy->add_subcommand("fit", "fit P0 and the energy model's scale coefficients to measured runs (Ceres, bounded, robust)");
  static std::string runs_path;
  static std::string terms_text = "p0,mech,copper,rotation";
  static double huber_wh = 0;
  static Format format = Format::Table;
  fit->add_option("--runs", runs_path,
                  "CSV: id,measured_wh,time_s[,mech_positive_j][,copper_a2s][,rotation_rad][,currents][,plan] (one measured run per row; "
                  "currents: the run's per-joint current log t_s,i1..in in A, giving copper_a2s; plan: the run's pickopt plan JSON, "
                  "whose quantities are used)")
      ->required();
  add_parsed_option(fit, "--terms", [](const std::string& t) { terms_text = t; },
                    "comma-separated terms: p0 (W x time), mech (x positive mechanical work), copper (ohm x integral (tau/K)^2), "
                    "rotation (J/rad x joint travel), offset (J per run)",
                    "TERMS", "p0,mech,copper,rotation");
  add_real_option(fit, "--huber", huber_wh, 0, 1e6, "Huber loss scale in Wh (0 = plain least squares)");
  add_format_option(fit, format);
  fit->callback([&out] {
    energy::EnergyFitOptions o;
    o.terms.clear();
    for (const auto& t : split_trimmed(terms_text, ','))
      if (!t.empty()) o.terms.push_back(t);
    o.huber_wh = huber_wh;
    auto runs = energy::read_measured_runs(runs_path);
    experiments::fill_runs_from_plans(runs, runs_path);
    const energy::EnergyFit f = energy::fit_energy(runs, o, option_where("--terms"));
    if (format == Format::Json) {
      nlohmann::json coefficients = nlohmann::json::array(), residuals = nlohmann::json::array();
      for (const auto& c : f.coefficients)
        coefficients.push_back({{"term", c.term}, {"unit", c.unit}, {"value", c.value},
                                {"std_error", c.std_error ? nlohmann::json(*c.std_error) : nlohmann::json(nullptr)}, {"at_bound", c.at_bound}});
      for (std::size_t i = 0; i < runs.size(); ++i) residuals.push_back({{"id", runs[i].id}, {"residual_wh", f.residual_wh[i]}});
      out.json({{"runs", f.runs}, {"coefficients", coefficients}, {"rms_residual_wh", f.rms_residual_wh}, {"residuals", residuals},
                {"notes", f.notes}, {"solver", f.solver_report}});
      return;
    }
    out.line(fmt::format("energy fit of {} run(s) from {}: rms residual {:.4g} Wh", f.runs, runs_path, f.rms_residual_wh));
    Table t({"term", "value", "std. error", "unit"});
    for (const auto& c : f.coefficients)
      t.row({c.term, fmt::format("{:.6g}", c.value), c.std_error ? fmt::format("{:.3g}", *c.std_error) : "-", c.unit + (c.at_bound ? " (at bound 0)" : "")});
    out.text += t.str();
    for (const auto& n : f.notes) out.line("note: " + n);
  });
}

}  // namespace pickopt::cli
