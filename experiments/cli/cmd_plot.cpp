// pickopt plot trend | convergence | route | moves | joints | residuals: option parsing and printing only; the figures are library
// code (plot.hpp), drawn by gnuplot.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "pickopt/core/file_output.hpp"
#include "pickopt/experiments/cli.hpp"
#include "pickopt/experiments/plot.hpp"
#include "pickopt/experiments/runner.hpp"

namespace pickopt::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
namespace ex = experiments;

// What every figure command takes: the image, its size and text, the script and data beside it.
struct FigureArgs {
  std::string out, script_out, data_out;
  ex::PlotLabels labels;
  ex::FigureStyle style;
  bool size_given = false;
  Format format = Format::Table;
};

void add_figure_options(CLI::App* sub, FigureArgs& a) {
  add_parsed_option(sub, "--out", [&a](const std::string& path) {
    ex::image_format_of(path, option_where("--out"));
    check_output_path(path, option_where("--out"));  // refused before any work is done
    a.out = path;
  }, "the image: .png (300 dpi), .svg or .pdf, written atomically", "FILE", "")->required();
  sub->add_option("--title", a.labels.title, "figure title (gnuplot enhanced text); default: derived from the rows");
  sub->add_option("--xlabel", a.labels.xlabel, "x axis label; default: the quantity and its unit");
  sub->add_option("--ylabel", a.labels.ylabel, "y axis label; default: the quantity and its unit");
  add_parsed_option(sub, "--size", [&a](const std::string& text) {
    const auto v = parse_numbers_option(text, "--size", 2);
    for (double x : v)
      if (x < 1 || x > 20) throw InputError(option_where("--size"), text, "out of range", "WIDTH,HEIGHT in inches, each in [1, 20]");
    a.style.width_in = v[0];
    a.style.height_in = v[1];
    a.size_given = true;
  }, "print size in inches (default: the figure's own, one paper column 3.5 in wide; routes side by side: 7 in)", "W,H", "");
  add_real_option(sub, "--font-pt", a.style.font_pt, 4, 30, "text size in points at the print size");
  add_output_option(sub, "--script-out", a.script_out, "also write the gnuplot script (data inline): gnuplot -d FILE > image");
  add_output_option(sub, "--data-out", a.data_out, "also write the plotted numbers (gnuplot data blocks)");
  add_format_option(sub, a.format);
}

void draw(const ex::Plot& plot, const std::string& kind, FigureArgs a, Output& out) {
  if (!a.size_given && plot.width_in > 0) {
    a.style.width_in = plot.width_in;
    a.style.height_in = plot.height_in;
  }
  for (const auto& n : plot.notes) out.warn(n);
  const ex::ImageFormat format = ex::image_format_of(a.out, option_where("--out"));
  // Script and data first: they are right whether or not this machine can draw them.
  if (!a.script_out.empty()) write_file_atomically(a.script_out, ex::gnuplot_script(plot, format, a.style), option_where("--script-out"));
  if (!a.data_out.empty()) write_file_atomically(a.data_out, plot.data, option_where("--data-out"));
  for (const auto& w : ex::render_plot(plot, a.out, option_where("--out"), a.style)) out.warn(w);
  const std::string format_name = format == ex::ImageFormat::Png ? "png" : format == ex::ImageFormat::Svg ? "svg" : "pdf";
  if (a.format == Format::Json) {
    json j{{"kind", kind}, {"out", a.out}, {"format", format_name}, {"width_in", a.style.width_in}, {"height_in", a.style.height_in}, {"notes", plot.notes}};
    j["script"] = a.script_out.empty() ? json(nullptr) : json(a.script_out);
    j["data"] = a.data_out.empty() ? json(nullptr) : json(a.data_out);
    out.json(j);
    return;
  }
  out.line(fmt::format("wrote {} ({} figure, {:.3g} x {:.3g} in){}{}", a.out, kind, a.style.width_in, a.style.height_in,
                       a.script_out.empty() ? "" : "; script " + a.script_out, a.data_out.empty() ? "" : "; data " + a.data_out));
}

std::vector<json> load_rows(const std::string& dir, Output& out) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(option_where("DIR"), dir, "not a directory", "an output directory of pickopt run --out");
  std::size_t torn = 0;
  auto rows = ex::read_rows(dir, &torn);
  if (torn > 0) out.warn(fmt::format("{}: {} row line(s) that do not parse were skipped (a write cut by a kill)", dir, torn));
  if (rows.empty()) throw InputError(option_where("DIR"), dir, "holds no rows (runs*.jsonl)", "an output directory of pickopt run --out");
  return rows;
}

std::string rows_source(const std::string& dir) { return (fs::path(dir) / "runs*.jsonl").string(); }

void add_pick_options(CLI::App* sub, ex::RunPick& pick) {
  sub->add_option("--run-id", pick.run_ids, "a run to show (repeatable; a unique prefix of 4+ digits will do)");
  sub->add_option("--entry", pick.entries, "show the best run of this entry (repeatable); default: the best run of every entry");
}

}  // namespace

void add_plot_command(CLI::App& app, Output& out) {
  auto* plot = app.add_subcommand("plot", "figures of run directories and calibrations with gnuplot (PNG, SVG, PDF)");
  // The figure kind is checked here, not by CLI11, so that a typo gets the nearest kind.
  plot->allow_extras();
  plot->callback([plot] {
    if (!plot->get_subcommands().empty()) return;
    const std::vector<std::string> kinds{"trend", "convergence", "route", "moves", "residuals", "joints"};
    const auto left = plot->remaining();
    throw InputError(option_where(""), left.empty() ? "" : left.front(),
                     left.empty() ? "which figure? (pickopt plot KIND ...)" : "unknown figure kind of 'pickopt plot'",
                     "trend, convergence, route, moves, residuals, joints" + (left.empty() ? std::string() : suggest(left.front(), kinds)));
  });

  {
    auto* sub = plot->add_subcommand("trend", "mean, min and std of a metric against a swept parameter (Zhang et al. 2024 Figs. 16-18)");
    static std::string dir;
    static ex::TrendRequest req;
    static FigureArgs a;
    sub->add_option("dir", dir, "output directory of pickopt run --out")->required();
    sub->add_option("--param", req.param, "swept column on the x axis (Ts = options.Ts)")->required();
    sub->add_option("--metric", req.metric, "numeric row column (cost, runtime_s, metrics.temperature_steps, ...)")->capture_default_str();
    sub->add_flag("--logx", req.logx, "logarithmic x axis (e.g. for Ts)");
    add_figure_options(sub, a);
    sub->callback([&out] {
      const auto rows = load_rows(dir, out);
      req.labels = a.labels;
      draw(ex::trend_plot(rows, req), "trend", a, out);
    });
  }
  {
    auto* sub = plot->add_subcommand("convergence", "best cost against the temperature step, evaluations or time (Zhang et al. 2024 Fig. 20)");
    static std::string dir, x = "auto";
    static ex::ConvergenceRequest req;
    static FigureArgs a;
    sub->add_option("dir", dir, "output directory of pickopt run --out (rows with trace: outputs: {trace: true})")->required();
    add_pick_options(sub, req.runs);
    add_parsed_option(sub, "--x", [](const std::string& t) {
      const std::vector<std::string> names{"auto", "step", "evaluations", "time"};
      if (std::find(names.begin(), names.end(), t) == names.end())
        throw InputError(option_where("--x"), t, "unknown x axis" + suggest(t, names), "auto, step, evaluations, time");
      x = t;
    }, "x axis: step (evaluations / M), evaluations, time; auto: step when every run has options.M", "auto|step|evaluations|time", "auto");
    sub->add_flag("--logx", req.logx, "logarithmic x axis");
    add_figure_options(sub, a);
    sub->callback([&out] {
      const auto rows = load_rows(dir, out);
      req.x = x == "step" ? ex::ConvergenceAxis::Step : x == "evaluations" ? ex::ConvergenceAxis::Evaluations
            : x == "time" ? ex::ConvergenceAxis::Time : ex::ConvergenceAxis::Auto;
      req.labels = a.labels;
      draw(ex::convergence_plot(rows, req, rows_source(dir)), "convergence", a, out);
    });
  }
  {
    auto* sub = plot->add_subcommand("route", "routes in visiting order, side by side on equal axes (Zhang et al. 2024 Figs. 19, 24)");
    static std::string dir;
    static ex::RouteRequest req;
    static FigureArgs a;
    sub->add_option("dir", dir, "output directory of pickopt run --out (rows with route_xyz: outputs: {route: true})")->required();
    add_pick_options(sub, req.runs);
    sub->add_flag("--labels", req.labels_on_points, "print each fruit's label beside it");
    add_figure_options(sub, a);
    sub->callback([&out] {
      const auto rows = load_rows(dir, out);
      req.labels = a.labels;
      draw(ex::route_plot(rows, req, rows_source(dir)), "route", a, out);
    });
  }
  {
    auto* sub = plot->add_subcommand("moves", "energy predictor against the dynamics energy, and E(A->B) against E(B->A), per move (moves task)");
    static std::string dir;
    static ex::MovesRequest req;
    static FigureArgs a;
    sub->add_option("dir", dir, "output directory of pickopt run --out of a moves descriptor (outputs: {moves: true})")->required();
    sub->add_option("--method", req.method, "the predictor on the left panel's x axis (ma-proxy, time, rotation)")->capture_default_str();
    add_figure_options(sub, a);
    sub->callback([&out] {
      const auto rows = load_rows(dir, out);
      req.labels = a.labels;
      draw(ex::moves_plot(rows, req, rows_source(dir)), "moves", a, out);
    });
  }
  {
    auto* sub = plot->add_subcommand("joints", "every joint's angle at each waypoint of a picking plan (Ma et al. 2023 Figs. 11-13)");
    static std::string file;
    static FigureArgs a;
    sub->add_option("file", file, "output of pickopt plan --format json")->required();
    add_figure_options(sub, a);
    sub->callback([&out] { draw(ex::joints_plot(ex::read_plan_json(file), a.labels), "joints", a, out); });
  }
  {
    auto* sub = plot->add_subcommand("energy", "energy per move of a picking plan: approach, pick, dwell and drop-off of every fruit (J, dynamics model)");
    static std::string file;
    static FigureArgs a;
    sub->add_option("file", file, "output of pickopt plan --format json (of a robot with inertials)")->required();
    add_figure_options(sub, a);
    sub->callback([&out] { draw(ex::energy_plot(ex::read_plan_json(file), a.labels), "energy", a, out); });
  }
  {
    auto* sub = plot->add_subcommand("allocation", "a multi-arm allocation (Zhang Fig. 13 style): reach discs, each arm's fruits and tour, unreachable fruits");
    static std::string file;
    static FigureArgs a;
    sub->add_option("file", file, "output of pickopt allocate --format json")->required();
    add_figure_options(sub, a);
    sub->callback([&out] { draw(ex::allocation_plot(ex::read_allocation_json(file), a.labels), "allocation", a, out); });
  }
  {
    auto* sub = plot->add_subcommand("residuals", "residual norm of every point pair (mm) of one or more calibrations");
    static std::vector<std::string> files;
    static ex::ResidualsRequest req;
    static bool no_loo = false;
    static FigureArgs a;
    sub->add_option("files", files, "outputs of pickopt calibrate --format json (same point pairs; one colour each)")->required();
    sub->add_flag("--no-loo", no_loo, "leave out the leave-one-out errors");
    add_figure_options(sub, a);
    sub->callback([&out] {
      std::vector<ex::CalibrationRecord> records;
      for (const auto& f : files) records.push_back(ex::read_calibration_json(f));
      req.leave_one_out = !no_loo;
      req.labels = a.labels;
      draw(ex::residuals_plot(records, req), "residuals", a, out);
    });
  }
}

}  // namespace pickopt::cli
