// Fitting energy-model coefficients to measured runs (energy_fit.hpp). The Ceres solve is the module
// libpickopt_energy_ceres.so (energy/modules/ceres_fit.cpp), loaded on the first fit (core/module.hpp).
#include "pickopt/energy/energy_fit.hpp"

#include <fmt/format.h>

#include <Eigen/SVD>
#include <algorithm>
#include <filesystem>
#include <cmath>
#include <map>

#include "ceres_module.hpp"
#include "pickopt/core/module.hpp"
#include "pickopt/core/options.hpp"
#include "pickopt/core/robot.hpp"
#include "pickopt/core/text_io.hpp"

namespace pickopt::energy {
namespace {

using detail::kJPerWh;
constexpr double kMaxQuantity = 1e15;

struct TermInfo {
  const char* name;
  const char* unit;
  const char* quantity;  ///< the runs-file column it multiplies ("" for offset)
};
constexpr TermInfo kTerms[] = {{"p0", "W", "time_s"},
                               {"mech", "J/J", "mech_positive_j"},
                               {"copper", "ohm", "copper_a2s"},
                               {"rotation", "J/rad", "rotation_rad"},
                               {"offset", "J", ""}};

const TermInfo& term_info(const std::string& name) {
  for (const auto& t : kTerms)
    if (name == t.name) return t;
  throw std::logic_error("energy fit: unknown term " + name);
}

double quantity(const MeasuredRun& r, const std::string& term) {
  if (term == "p0") return r.time_s;
  if (term == "mech") return r.mech_positive_j;
  if (term == "copper") return r.copper_a2s;
  if (term == "rotation") return r.rotation_rad;
  return 1.0;  // offset
}

std::string joined(const std::vector<std::string>& v) { return fmt::format("{}", fmt::join(v, ", ")); }

}  // namespace

const std::vector<std::string>& energy_fit_terms() {
  static const std::vector<std::string> t = [] {
    std::vector<std::string> v;
    for (const auto& x : kTerms) v.emplace_back(x.name);
    return v;
  }();
  return t;
}

namespace {

/// A comma-separated table with a header line: blank lines and '#' comments skipped, every row as many cells as the
/// header (InputError at file:line otherwise). Shared by the runs file and the current logs.
struct CsvTable {
  std::vector<std::string> header;
  int header_line = 0;
  struct Row {
    int line;
    std::vector<std::string> cells;
  };
  std::vector<Row> rows;
};
CsvTable read_csv_table(const std::string& text, const std::string& source, const std::string& allowed) {
  const auto lines = split_lines(text);
  CsvTable t;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string l = trim(lines[i]);
    if (l.empty() || l[0] == '#') continue;
    const int lineno = static_cast<int>(i + 1);
    auto cells = split_trimmed(lines[i], ',');
    if (t.header_line == 0) {
      t.header = std::move(cells);
      t.header_line = lineno;
      continue;
    }
    if (cells.size() != t.header.size())
      throw InputError({source, lineno, ""}, l, fmt::format("{} cells, the header has {}", cells.size(), t.header.size()), allowed);
    t.rows.push_back({lineno, std::move(cells)});
  }
  if (t.header_line == 0) throw InputError({source, 0, ""}, "", "no header", allowed);
  return t;
}

}  // namespace

std::vector<MeasuredRun> parse_measured_runs(const std::string& text, const std::string& source) {
  const std::string allowed = "a CSV with the header id,measured_wh,time_s[,mech_positive_j][,copper_a2s][,rotation_rad][,currents][,plan]";
  const CsvTable table = read_csv_table(text, source, allowed);
  const auto& header = table.header;
  const int header_line = table.header_line;
  std::map<std::string, std::size_t> col;
  for (std::size_t c = 0; c < header.size(); ++c) {
    static const std::vector<std::string> known{"id", "measured_wh", "time_s", "mech_positive_j", "copper_a2s", "rotation_rad", "currents", "plan"};
    if (std::find(known.begin(), known.end(), header[c]) == known.end())
      throw InputError({source, header_line, header[c]}, header[c], "unknown column" + did_you_mean(header[c], known), joined(known));
    if (!col.emplace(header[c], c).second) throw InputError({source, header_line, header[c]}, header[c], "column given twice", allowed);
  }
  for (const char* required : {"id", "measured_wh", "time_s"})
    if (!col.count(required)) throw InputError({source, header_line, required}, "", "missing column", allowed);
  std::vector<MeasuredRun> runs;
  for (const auto& row : table.rows) {
    const int lineno = row.line;
    const auto& cells = row.cells;
    MeasuredRun r;
    r.line = lineno;
    r.id = cells[col["id"]];
    auto real = [&](const char* name, double lo) { return parse_real(cells[col[name]], {source, lineno, name}, lo, kMaxQuantity); };
    r.measured_wh = real("measured_wh", 0);
    r.time_s = real("time_s", 0);
    if (!(r.measured_wh > 0)) throw InputError({source, lineno, "measured_wh"}, cells[col["measured_wh"]], "a run uses some energy", "> 0 Wh");
    if (!(r.time_s > 0)) throw InputError({source, lineno, "time_s"}, cells[col["time_s"]], "a run takes some time", "> 0 s");
    auto optional = [&](const char* name, double& field) {  // an empty cell: the quantity is unknown (or the plan's)
      if (col.count(name) && !cells[col[name]].empty()) field = real(name, 0);
    };
    optional("mech_positive_j", r.mech_positive_j);
    optional("copper_a2s", r.copper_a2s);
    optional("rotation_rad", r.rotation_rad);
    auto beside = [&](const std::string& file) {  // a file named in the runs file: relative to its folder
      const std::filesystem::path p(file);
      return p.is_relative() ? (std::filesystem::path(source).parent_path() / p).string() : file;
    };
    if (col.count("currents") && !cells[col["currents"]].empty()) {  // measured currents: the copper term's quantity
      if (!std::isnan(r.copper_a2s))
        throw InputError({source, lineno, "copper_a2s"}, cells[col["copper_a2s"]], "the row names a current log, which gives copper_a2s: give one or the other",
                         "an empty cell, or no current log");
      r.currents = beside(cells[col["currents"]]);
      try {
        r.copper_a2s = current_log_a2s(read_text_file(r.currents, "current log", "a CSV t_s,<one current column per joint> in A"), r.currents);
      } catch (const InputError& e) {
        throw InputError({source, lineno, "currents"}, r.currents, std::string("run ") + r.id + ": " + e.what(), "a current log CSV t_s,i1,...,in (A)");
      }
    }
    if (col.count("plan") && !cells[col["plan"]].empty()) {
      for (const char* q : {"mech_positive_j", "copper_a2s", "rotation_rad"})  // a current log may give the copper term
        if (col.count(q) && !cells[col[q]].empty())
          throw InputError({source, lineno, q}, cells[col[q]], "the row names a plan, whose quantities are computed: give one or the other",
                           "an empty cell, or no plan");
      r.plan = beside(cells[col["plan"]]);
    }
    runs.push_back(r);
  }
  if (runs.empty()) throw InputError({source, 0, ""}, "", "no runs", "at least one row below the header");
  return runs;
}

double current_log_a2s(const std::string& text, const std::string& source) {
  const std::string allowed = "a CSV with the header t_s,<one current column per joint> (A), time strictly increasing";
  const auto lines = split_lines(text);
  const CsvTable table = read_csv_table(text, source, allowed);
  const auto& header = table.header;
  if (header.empty() || header[0] != "t_s" || header.size() < 2 || header.size() > 1 + static_cast<std::size_t>(kMaxJoints))
    throw InputError({source, table.header_line, header.empty() ? "" : header[0]}, trim(lines[static_cast<std::size_t>(table.header_line - 1)]),
                     "not a current log header", "t_s then 1 to 12 current columns");
  double integral = 0, t_prev = 0, sq_prev = 0;
  int rows = 0, prev_line = 0;
  for (const auto& row : table.rows) {
    const int lineno = row.line;
    const auto& cells = row.cells;
    const double t = parse_real(cells[0], {source, lineno, "t_s"}, -kMaxQuantity, kMaxQuantity);
    double sq = 0;
    for (std::size_t c = 1; c < cells.size(); ++c) {
      const double a = parse_real(cells[c], {source, lineno, header[c]}, -1e6, 1e6);
      sq += a * a;
    }
    if (rows > 0) {
      if (!(t > t_prev))
        throw InputError({source, lineno, "t_s"}, cells[0], fmt::format("time does not increase (line {} has {})", prev_line, format_number(t_prev)),
                         "t_s strictly increasing");
      integral += 0.5 * (sq + sq_prev) * (t - t_prev);  // trapezoid rule
    }
    t_prev = t;
    sq_prev = sq;
    prev_line = lineno;
    ++rows;
  }
  if (rows < 2) throw InputError({source, 0, ""}, fmt::format("{} row(s)", rows), "a current log needs at least 2 samples", allowed);
  return integral;
}

std::vector<MeasuredRun> read_measured_runs(const std::string& path) {
  return parse_measured_runs(read_text_file(path, "measured runs", "a CSV id,measured_wh,time_s[,...]"), path);
}

EnergyFit fit_energy(const std::vector<MeasuredRun>& runs, const EnergyFitOptions& o, const InputError::Where& where) {
  const auto& names = energy_fit_terms();
  if (o.terms.empty()) throw InputError(where, "", "no terms to fit", joined(names));
  for (std::size_t k = 0; k < o.terms.size(); ++k) {
    if (std::find(names.begin(), names.end(), o.terms[k]) == names.end())
      throw InputError(where, o.terms[k], "unknown term" + did_you_mean(o.terms[k], names), joined(names));
    if (std::find(o.terms.begin(), o.terms.begin() + static_cast<std::ptrdiff_t>(k), o.terms[k]) != o.terms.begin() + static_cast<std::ptrdiff_t>(k))
      throw InputError(where, o.terms[k], "term given twice", joined(names));
  }
  if (!(o.huber_wh >= 0) || !std::isfinite(o.huber_wh)) throw InputError(where, format_number(o.huber_wh), "Huber scale out of range", ">= 0 Wh");
  const std::size_t n = runs.size(), k = o.terms.size();
  std::vector<std::string> available;  // the terms whose quantity every run has
  for (const auto& t : names)
    if (std::all_of(runs.begin(), runs.end(), [&](const MeasuredRun& r) { return !std::isnan(quantity(r, t)); })) available.push_back(t);
  for (const auto& t : o.terms)
    for (const auto& r : runs)
      if (std::isnan(quantity(r, t)))
        throw InputError(where, t, fmt::format("run {} (line {}) has no {} column", r.id, r.line, term_info(t).quantity),
                         "terms from what these runs have: " + joined(available) +
                             (available.size() <= 2 ? " (runs with only time and energy determine P0 and a fixed offset, nothing else)" : ""));
  // what the runs determine: X (n x k), columns scaled; a term is determined iff no null-space direction touches it
  Eigen::MatrixXd X(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(k));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < k; ++j) X(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = quantity(runs[i], o.terms[j]);
  for (Eigen::Index j = 0; j < X.cols(); ++j) {
    const double norm = X.col(j).norm();
    if (norm > 0) X.col(j) /= norm;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(X, Eigen::ComputeFullV);
  const Eigen::VectorXd s = svd.singularValues();
  const double tol = 1e-9 * std::max(1.0, s.size() > 0 ? s[0] : 0.0);
  Eigen::Index rank = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i) rank += s[i] > tol;
  if (static_cast<std::size_t>(rank) < k) {
    const Eigen::MatrixXd null = svd.matrixV().rightCols(static_cast<Eigen::Index>(k) - rank);
    std::vector<std::string> determined, not_determined;
    for (std::size_t j = 0; j < k; ++j) (null.row(static_cast<Eigen::Index>(j)).norm() < 1e-6 ? determined : not_determined).push_back(o.terms[j]);
    const std::string why = n < k ? fmt::format("{} run(s) for {} coefficients", n, k)
                                  : "the runs' quantities for " + joined(not_determined) + " are proportional to each other's or to the other terms'";
    throw InputError(where, joined(o.terms), "under-determined fit: " + why,
                     determined.empty() ? "more runs, with quantities that vary independently"
                                        : "terms " + joined(determined) + " (what these runs determine), or more runs that vary the others");
  }
  // the fit: theta >= 0, optionally Huber
  std::vector<double> theta(k, 0.0);
  {
    // start from the unconstrained least-squares solution clipped at 0 (the problem is linear)
    Eigen::MatrixXd A(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(k));
    Eigen::VectorXd b(static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < k; ++j) A(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = quantity(runs[i], o.terms[j]);
      b[static_cast<Eigen::Index>(i)] = runs[i].measured_wh * kJPerWh;
    }
    const Eigen::VectorXd x = A.colPivHouseholderQr().solve(b);
    for (std::size_t j = 0; j < k; ++j) theta[j] = std::max(0.0, x[static_cast<Eigen::Index>(j)]);
  }
  std::vector<std::vector<double>> quantities;
  std::vector<double> measured_j;
  for (const auto& r : runs) {
    quantities.emplace_back();
    for (const auto& t : o.terms) quantities.back().push_back(quantity(r, t));
    measured_j.push_back(r.measured_wh * kJPerWh);
  }
  const detail::BoundedFitResult solved = module_table<detail::EnergyCeresModule>("energy_ceres")
                                              .bounded_fit(quantities, measured_j, o.huber_wh, n > k, theta);
  if (!solved.usable) throw InfeasibleError("energy fit: Ceres found no usable solution: " + solved.message);

  EnergyFit f;
  f.runs = n;
  f.solver_report = solved.report;
  double ssr = 0;
  for (const auto& r : runs) {
    double e = 0;
    for (std::size_t j = 0; j < k; ++j) e += theta[j] * quantity(r, o.terms[j]);
    const double res = e / kJPerWh - r.measured_wh;
    f.residual_wh.push_back(res);
    ssr += res * res;
  }
  f.rms_residual_wh = std::sqrt(ssr / static_cast<double>(n));
  std::vector<double> se(k, std::numeric_limits<double>::quiet_NaN());
  if (n > k) {
    if (solved.covariance_computed) {
      const std::vector<double>& c = solved.covariance;
      const double variance = ssr / static_cast<double>(n - k);  // a-posteriori, Wh^2 (residuals are in Wh)
      for (std::size_t j = 0; j < k; ++j) se[j] = std::sqrt(std::max(0.0, c[j * k + j] * variance));
    } else {
      f.notes.push_back("standard errors not computed: ceres::Covariance failed (rank-deficient Jacobian at the solution)");
    }
  } else {
    f.notes.push_back(fmt::format("{} runs for {} coefficients: an exact fit, no standard errors (record more runs)", n, k));
  }
  for (std::size_t j = 0; j < k; ++j) {
    FittedCoefficient c;
    c.term = o.terms[j];
    c.unit = term_info(o.terms[j]).unit;
    c.value = theta[j];
    if (!std::isnan(se[j])) c.std_error = se[j];
    c.at_bound = theta[j] <= 1e-12;
    if (c.at_bound) f.notes.push_back(c.term + " is at its bound 0: the runs would rather have it negative");
    f.coefficients.push_back(c);
  }
  return f;
}

}  // namespace pickopt::energy
