#pragma once
// Fitting an energy model's coefficients to measured runs (issue 11, `pickopt energy fit`).
//
// A run's measured energy is modelled as a sum of terms, each a coefficient times one of the run's quantities:
//   p0        idle power P0 (W)            x  the run's duration T (s)
//   mech      drive efficiency factor      x  the positive mechanical work sum_i integral max(tau_i w_i, 0) dt (J)
//   copper    winding resistance scale     x  sum_i integral (tau_i / K_i)^2 dt (A^2 s; the coefficient is in ohm)
//   rotation  friction energy per radian   x  sum_i |delta theta_i| (rad; J/rad)
//   offset    a fixed energy per run (J)   x  1
// E_run = sum_k theta_k x_k. The fit is a bounded (theta >= 0), optionally robust (Huber) least-squares problem
// solved with Ceres; standard errors come from ceres::Covariance scaled by the residual variance SSR / (n - k).
// Before any fit, the runs' quantities are checked for what they determine: fewer runs than terms, or terms whose
// quantities are proportional across the runs (e.g. Ma et al. 2023's three rows give only T and E: they determine
// P0 and nothing else), are refused with the reason and the terms that the runs do determine.
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "pickopt/core/errors.hpp"

namespace pickopt::energy {

/// The quantities of one measured run (absent quantities are NaN).
struct MeasuredRun {
  std::string id;
  int line = 0;                      ///< in the runs file, for messages
  double measured_wh = 0;            ///< what the meter read
  double time_s = 0;                 ///< the run's duration
  double mech_positive_j = std::numeric_limits<double>::quiet_NaN();
  double copper_a2s = std::numeric_limits<double>::quiet_NaN();
  double rotation_rad = std::numeric_limits<double>::quiet_NaN();
  std::string currents;              ///< column `currents`: a per-joint current log whose integral of sum i^2 is copper_a2s
  std::string plan;                  ///< column `plan`: the run's plan file (resolved against the runs file's folder), whose
                                     ///< quantities the caller fills in (experiments::fill_runs_from_plans); "" = none
};

/// The term names, in order: p0, mech, copper, rotation, offset.
const std::vector<std::string>& energy_fit_terms();

struct EnergyFitOptions {
  std::vector<std::string> terms{"p0", "mech", "copper", "rotation"};  ///< which terms to fit
  double huber_wh = 0;  ///< Huber loss scale in Wh (0 = plain least squares)
};

struct FittedCoefficient {
  std::string term, unit;
  double value = 0;
  std::optional<double> std_error;  ///< none when n == k (no residual degrees of freedom) or the covariance failed
  bool at_bound = false;            ///< pinned at 0 by the bound
};

struct EnergyFit {
  std::vector<FittedCoefficient> coefficients;
  std::size_t runs = 0;
  double rms_residual_wh = 0;
  std::vector<double> residual_wh;  ///< per run: model - measured
  std::string solver_report;
  std::vector<std::string> notes;
};

/// Read a runs file (CSV with a header): id, measured_wh, time_s, and optionally mech_positive_j, copper_a2s,
/// rotation_rad, plan (a plan JSON per run instead of the three quantities; relative paths against the runs file's
/// folder), currents (a per-joint current log per run: its measured integral of sum i^2 dt is the run's copper_a2s).
/// InputError at file:line: column for a bad cell, for a row giving both a plan and a quantity, or both a current
/// log and copper_a2s.
std::vector<MeasuredRun> read_measured_runs(const std::string& path);
std::vector<MeasuredRun> parse_measured_runs(const std::string& text, const std::string& source);

/// A per-joint current log (CSV with a header t_s,<one column per joint>, amps motor side, at least 2 rows, t strictly
/// increasing): the trapezoid-rule integral of sum_i i_i^2 dt (A^2 s). InputError at file:line: column otherwise.
double current_log_a2s(const std::string& text, const std::string& source);

/// Fit. InputError (at `where`, naming the runs' source) for an unknown term, a term whose quantity some run lacks,
/// fewer runs than terms, or terms the runs cannot tell apart (the message names the terms they do determine).
EnergyFit fit_energy(const std::vector<MeasuredRun>& runs, const EnergyFitOptions& options, const InputError::Where& where);

}  // namespace pickopt::energy
