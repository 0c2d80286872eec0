// pickopt run [DESCRIPTOR]  (and the no-argument default)
#include <fmt/format.h>

#include "pickopt/core/file_output.hpp"
#include "pickopt/experiments/cli.hpp"
#include "pickopt/experiments/descriptor.hpp"

namespace pickopt::cli {

void add_run_command(CLI::App& app, Output& out) {
  auto* sub = app.add_subcommand("run", "run an experiment descriptor (YAML); without a file, the embedded default");
  static std::string file;
  static std::string rows_out;
  static Format format = Format::Table;
  sub->add_option("descriptor", file, "experiment descriptor file (default: the embedded default experiment)");
  add_output_option(sub, "--rows", rows_out, "also write one JSON row per run to this file (JSON Lines)");
  add_format_option(sub, format);
  sub->callback([&out] {
    const auto d = file.empty() ? experiments::default_descriptor() : experiments::load_descriptor(file);
    const auto report = experiments::run_experiment(d);
    for (const auto& w : report.warnings) out.warn(w);
    const auto rows = experiments::report_rows(report);
    if (!rows_out.empty()) {
      std::string lines;
      for (const auto& r : rows) lines += r.dump() + "\n";
      write_file_atomically(rows_out, lines, option_where("--rows"));
    }
    if (format == Format::Json) out.json({{"experiment", d.name}, {"instance", report.instance}, {"n", report.n}, {"rows", rows}});
    else out.text += experiments::report_table(report);
  });
}

void run_default(Output& out) {
  const auto report = experiments::run_experiment(experiments::default_descriptor());
  out.text += experiments::report_table(report);
}

}  // namespace pickopt::cli
