#pragma once
// Figures with gnuplot: parameter trends of a run directory (Zhang et al. 2024 Figs. 16-18), SA convergence
// (Fig. 20), routes (Figs. 19 and 24), energy predictors against the dynamics model (moves) and calibration
// residuals. A Plot is its data (gnuplot data blocks, the
// numbers a reader can check) and the commands that draw it; rendering pipes one self-contained script (terminal
// and size, the data as the datablock $data, the commands) to gnuplot and writes the image gnuplot prints through
// write_file_atomically, so a failed plot leaves no file. Sizes are print sizes: a figure is one paper column wide
// (3.5 in, 8 pt text, 1 pt lines; routes side by side take the page, 7 in), each kind choosing its height
// (Plot::height_in); PNG is rendered at 300 dpi (3.5 x 2.33 in: 1050 x 700 pixels), SVG at 96 px per inch.
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pickopt/core/errors.hpp"

namespace pickopt::experiments {

enum class ImageFormat { Png, Svg, Pdf };

/// The format a path's extension names (.png, .svg, .pdf, any case); InputError at `where` for another one.
ImageFormat image_format_of(const std::string& path, const InputError::Where& where);

/// The figure on paper: its size, text and line size; PNG pixels = inches x dpi.
struct FigureStyle {
  double width_in = 3.5;   ///< one column of a two-column paper
  double height_in = 7.0 / 3;  ///< 3:2
  double font_pt = 8;
  double line_pt = 1;
  int dpi = 300;
};

/// What a figure shows: numbers and drawing commands, separately, so tests and readers can check the numbers.
struct Plot {
  std::string data;      ///< '#' comment lines and blocks of numbers separated by two blank lines (gnuplot `index`)
  std::string commands;  ///< gnuplot commands reading the data as $data and the print size as PICKOPT_WIDTH_IN,
                         ///< PICKOPT_HEIGHT_IN, PICKOPT_FONT_PT (PICKOPT_FONT_UNIT: terminal font units per point)
  std::vector<std::string> notes;  ///< what was left out (rows without the column, failed runs): for warnings
  double width_in = 0, height_in = 0;  ///< the size this figure is drawn for (a command's --size overrides it); 0: the style's
};

/// The script gnuplot runs: encoding, terminal and size for `format` (pngcairo, else png; svg; pdfcairo), the data as
/// the datablock $data, the commands. Self-contained: `gnuplot script.gp > figure.png` draws the figure again.
std::string gnuplot_script(const Plot& plot, ImageFormat format, const FigureStyle& style = {});

/// The gnuplot to run: $PICKOPT_GNUPLOT when set (an executable path), else `gnuplot` on PATH; "" when none.
std::string find_gnuplot();

/// Render `plot` into `path` (format from its extension). The path is checked before gnuplot runs (InputError at
/// `where`); gnuplot (-d: no init files) reads the script on standard input and prints the image, which is
/// written atomically. InfeasibleError when gnuplot is missing (names the Debian package gnuplot-nox), fails
/// (with its message), runs over 120 s, or prints no image of the format. Returns gnuplot's warnings.
std::vector<std::string> render_plot(const Plot& plot, const std::string& path, const InputError::Where& where,
                                     const FigureStyle& style = {});

// ---- figures of run rows (runner.hpp read_rows) ----------------------------------------------------------------

/// Axis text that overrides the derived one ("" keeps it).
struct PlotLabels {
  std::string title, xlabel, ylabel;
};

struct TrendRequest {
  std::string param;            ///< swept column: exact (options.Ts) or the one column ending in ".Ts"
  std::string metric = "cost";  ///< numeric row column
  bool logx = false;
  PlotLabels labels;
};

/// Zhang et al. 2024 Figs. 16-18: mean and min (upper panel) and standard deviation (n - 1, lower panel) of
/// `metric` over the ok rows against `param`, one line per entry and combination of the other swept columns, points
/// in increasing `param`; the key under both panels; 3.5 x 3 in (taller for more than 2 lines). Data: one block per
/// line, columns param, runs, mean, min, std, median. Rows without `param` are left out (a note). InputError at
/// --param / --metric for a column that is missing or not numeric (the columns there are listed, swept ones first,
/// with the nearest), at --param when it does not vary, at --logx when a value is <= 0.
Plot trend_plot(const std::vector<nlohmann::json>& rows, const TrendRequest& request);

/// The runs a convergence or route figure shows: these run ids (in this order), else the best ok run (least
/// cost, first in row order on a tie) of each listed entry, else of every entry in order of appearance.
struct RunPick {
  std::vector<std::string> run_ids;
  std::vector<std::string> entries;
};
/// InputError at --run-id / --entry for an id or label not in the rows (nearest named), a failed run, an entry
/// without an ok run.
std::vector<nlohmann::json> pick_runs(const std::vector<nlohmann::json>& rows, const RunPick& pick);

/// The x axis of a convergence figure: the temperature step (evaluations / options.M) when every picked row has
/// options.M, else the cost evaluations (Auto); or one of them, or the run time.
enum class ConvergenceAxis { Auto, Step, Evaluations, Time };

struct ConvergenceRequest {
  RunPick runs;
  ConvergenceAxis x = ConvergenceAxis::Auto;
  bool logx = false;
  PlotLabels labels;
};

/// Zhang et al. 2024 Fig. 20: the best cost so far against the temperature step, the cost evaluations or the time
/// (see ConvergenceAxis), from each row's "trace" ([[evaluations, time_s, cost], ...], every improvement of the
/// best), drawn as steps and held to the row's final evaluations / runtime_s. Data: one block per run, columns x,
/// evaluations, time_s, cost. InputError (file `source`, key trace, value the run id) for a picked row without a
/// trace (run the descriptor with `outputs: {trace: true}`) or a malformed one; when every entry is shown, entries
/// without traces are left out (a note) unless none has one. InputError at --x for Step without options.M,
/// at --logx for x values <= 0.
Plot convergence_plot(const std::vector<nlohmann::json>& rows, const ConvergenceRequest& request,
                      const std::string& source = "rows");

/// At most this many routes (panels) in one figure.
inline constexpr std::size_t kMaxRoutePanels = 6;

struct RouteRequest {
  RunPick runs;
  bool labels_on_points = false;  ///< print each fruit's label beside it
  PlotLabels labels;
};

/// Zhang et al. 2024 Figs. 19 and 24: each picked run's route ("route_xyz", metres, in visiting order; the loop
/// closed when problem.end is "closed") in its own panel, side by side (up to 3 a row) on equal axes (x, y in m, one
/// scale for all panels), start (and the end of an open path) marked, entry and cost in the panel's title, one key
/// under all panels. Data: one block per run, columns order, x, y, z, label ("route", else the position; the start
/// repeated at the end of a closed tour). InputError at `source` for a picked row without route_xyz (run with
/// `outputs: {route: true}`) or a malformed one; at --run-id / --entry (DIR when every entry is shown) for more
/// than kMaxRoutePanels runs.
Plot route_plot(const std::vector<nlohmann::json>& rows, const RouteRequest& request, const std::string& source = "rows");

struct MovesRequest {
  std::string method = "ma-proxy";  ///< the predictor on the x axis of the left panel (the rows' `method`)
  PlotLabels labels;
};

/// The moves task (issue 11), two panels side by side (7 in): the predictor's value of every move against its dynamics
/// energy E(A -> B), and E(A -> B) against E(B -> A) of the same pair on equal axes with the line of equal energy;
/// one colour per move scenario (problem.source and the problem columns that vary within it), the repetitions
/// pooled, each with its pooled Pearson r in the key. Data: one block per scenario, columns value, energy_j,
/// energy_reverse_j, time_s. InputError at --method for a predictor no ok row has (the rows' predictors listed), at
/// `source` (key move_values) when no row of it has per-move values (run with `outputs: {moves: true}`) or one is
/// malformed.
Plot moves_plot(const std::vector<nlohmann::json>& rows, const MovesRequest& request, const std::string& source = "rows");

// ---- calibration residuals (`pickopt calibrate --format json`) -------------------------------------------------

/// One calibration result and the name its bars carry in the legend.
struct CalibrationRecord {
  std::string name;     ///< the method, or the file's stem when two files have the same method
  std::string source;   ///< the file
  std::vector<double> residual_mm, loo_mm;  ///< per pair; loo NaN where the JSON has null (or absent entirely)
  std::vector<bool> inlier;  ///< "inliers": 1/0 (as pickopt calibrate writes them) or true/false; all true when absent
  double rms_mm = 0;         ///< "rms_m" (over the inliers), else the rms of all residuals
};

/// Read `pickopt calibrate --format json` output: InputError naming the file and key (residuals_m, inliers,
/// loo_errors_m, rms_m) for a file that is not one.
CalibrationRecord read_calibration_json(const std::string& path);

/// A joint-space plan as `pickopt plan --format json` writes it: for every fruit in picking order its waypoints'
/// joint angles in degrees.
struct PlanAngles {
  std::string source, solver, objective;
  std::vector<std::string> fruit_ids;
  std::vector<std::vector<std::vector<double>>> waypoints_deg;  ///< per fruit: pre-pick, pick[, drop-off] angles
  /// per fruit: its segments' kind (approach, pick, dwell, drop_off) and energy (J); empty when the plan has none
  std::vector<std::vector<std::pair<std::string, double>>> segment_energy_j;
};
/// Read a plan JSON; InputError naming the file and key for anything else (nesting bounded, as every JSON reader).
PlanAngles read_plan_json(const std::string& path);
/// Ma et al. 2023 Figs. 11-13: every joint's angle (deg) at each waypoint of the plan in order (pre-pick, pick,
/// drop-off per fruit), one line per joint, the fruits marked on the x axis, one paper column wide. Data: one block per joint,
/// columns waypoint index, angle_deg.
Plot joints_plot(const PlanAngles& plan, const PlotLabels& labels);
/// Energy per move: per fruit in picking order, its approach, pick, dwell and drop-off energies (J, the dynamics model)
/// as stacked bars. Data: one row per fruit: order id approach pick dwell drop_off. InputError naming the plan and
/// fruits[0].segments when the plan has no segment energies (a robot without inertials).
Plot energy_plot(const PlanAngles& plan, const PlotLabels& labels);

/// A multi-arm allocation as `pickopt allocate --format json` writes it (the fields a figure needs).
struct AllocationFigure {
  std::string source, method, makespan_unit, reach;
  double makespan = 0;
  bool proven_optimal = false;
  std::vector<Eigen::Vector2d> fruit_xy;  ///< per fruit row
  struct Arm {
    std::string name;
    Eigen::Vector2d base = Eigen::Vector2d::Zero(), home = Eigen::Vector2d::Zero();
    std::vector<std::size_t> order;  ///< 0-based fruit rows in visiting order
    double cost = 0;
    double reach_radius_m = 0;       ///< the disc or the fitted circle; 0: not drawn (IK reach)
  };
  std::vector<Arm> arms;
  std::vector<std::size_t> unreachable;
};
/// InputError at the file's key (missing, wrong type, a row out of range) naming what is allowed.
AllocationFigure read_allocation_json(const std::string& path);
/// Zhang et al. 2024 Fig. 13 style: each arm's reach disc (when known), its fruits and closed tour from its home in one
/// colour per arm, bases as squares, unreachable fruits as grey crosses; equal axes in metres. Data: one block per
/// arm (its tour: home, fruits, home as x y row), then the bases (x y radius), then the unreachable fruits.
Plot allocation_plot(const AllocationFigure& figure, const PlotLabels& labels);

struct ResidualsRequest {
  bool leave_one_out = true;  ///< also the leave-one-out errors (each pair predicted by a fit without it)
  PlotLabels labels;
};

/// Residual norm of every point pair (mm) as bars side by side, one colour per calibration, outliers (not inliers)
/// hatched, each calibration's rms as a dashed line, leave-one-out errors as crosses; the key under the axes. Data:
/// one block per calibration, columns pair, x (the bar's centre), residual_mm, loo_mm (NaN when absent), inlier
/// (1/0). InputError when the files hold different pair counts.
Plot residuals_plot(const std::vector<CalibrationRecord>& records, const ResidualsRequest& request);

}  // namespace pickopt::experiments
