// pickopt bench: every chosen solver on the TSPLIB instances with proven optima (shared/data/tsplib),
// printing cost, gap to the optimum, runtime and evaluations per second. Figures, not pass/fail.
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "pickopt/core/errors.hpp"
#include "pickopt/experiments/cli.hpp"
#include "pickopt/experiments/problem_source.hpp"
#include "pickopt/experiments/solve_runs.hpp"

namespace pickopt::cli {
namespace {
struct Optimum {
  std::string name;
  std::size_t n;
  double optimum;
};

std::vector<Optimum> read_optima(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError({path, 0, ""}, path, "cannot open TSPLIB optima table", "shared/data/tsplib/optima.csv (see --data)");
  std::vector<Optimum> out;
  std::string line;
  std::getline(in, line);  // header name,type,n,optimum
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::string name, type, n, opt;
    std::getline(ss, name, ',');
    std::getline(ss, type, ',');
    std::getline(ss, n, ',');
    std::getline(ss, opt, ',');
    out.push_back({name, static_cast<std::size_t>(parse_finite_double(n, {path, lineno, "n"})), parse_finite_double(opt, {path, lineno, "optimum"})});
  }
  return out;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}
}  // namespace

void add_bench_command(CLI::App& app, Output& out) {
  auto* sub = app.add_subcommand("bench", "benchmark solvers on TSPLIB instances with proven optima (prints figures)");
  static std::string data = "../shared/data/tsplib";
  static std::string solver_list = "nearest,2opt,oropt,ls,sa,aco-pso,bnb";
  static std::string only;
  static std::size_t max_n = 1002;
  static std::size_t runs = 1;
  static std::uint64_t seed = 1;
  static double max_time = 10.0;
  static std::vector<std::string> sets;
  static Format format = Format::Table;
  sub->add_option("--data", data, "folder with the .tsp files and optima.csv")->capture_default_str();
  sub->add_option("--solvers", solver_list, "comma-separated solver names")->capture_default_str();
  sub->add_option("--instances", only, "comma-separated instance names (default: all in optima.csv up to --max-n)");
  sub->add_option("--max-n", max_n, "largest instance size")->capture_default_str();
  sub->add_option("--runs", runs, "runs per solver and instance (seed, seed+1, ...)")->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--seed", seed, "master seed")->capture_default_str();
  sub->add_option("--max-time", max_time, "wall-time budget per run, s (0 = none)")->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--set", sets, "solver option solver.key=value (repeatable), e.g. sa.alpha=0.995");
  add_format_option(sub, format);
  sub->callback([&out] {
    const auto optima = read_optima((std::filesystem::path(data) / "optima.csv").string());
    const auto names = split(solver_list);
    const auto wanted = split(only);
    const auto& registry = solvers::SolverRegistry::builtin();
    std::map<std::string, Settings> per_solver;
    for (const auto& name : names) registry.info(name);  // unknown names fail before any run
    for (const auto& s : sets) {
      Setting st = parse_setting(s, {"command line", 0, "--set"});
      const auto dot = st.key.find('.');
      if (dot == std::string::npos) throw InputError({"command line", 0, "--set"}, s, "expected solver.key=value", "e.g. sa.alpha=0.995");
      const std::string solver = st.key.substr(0, dot);
      st.key = st.key.substr(dot + 1);
      registry.info(solver);
      per_solver[solver].push_back(st);
    }
    nlohmann::json rows = nlohmann::json::array();
    Table table({"instance", "n", "solver", "cost", "optimum", "gap (%)", "runtime (s)", "evals/s", "termination"});
    for (const auto& o : optima) {
      if (o.n > max_n) continue;
      if (!wanted.empty() && std::find(wanted.begin(), wanted.end(), o.name) == wanted.end()) continue;
      experiments::ProblemSpec spec;
      spec.instance = (std::filesystem::path(data) / (o.name + ".tsp")).string();
      const SequencingProblem problem = experiments::build_problem(spec);
      for (const auto& name : names) {
        experiments::RunSpec run;
        run.solver = name;
        run.settings = per_solver[name];
        run.runs = runs;
        run.seed = seed;
        run.budget.max_time_s = max_time;
        std::string termination;
        experiments::SolveSummary s;
        try {
          s = experiments::solve_runs(problem, run);
          termination = solvers::to_string(s.best().result.termination);
        } catch (const InputError& e) {  // e.g. held-karp refusing a large n: a row that says so
          rows.push_back({{"instance", o.name}, {"n", o.n}, {"solver", name}, {"refused", e.what()}});
          table.row({o.name, std::to_string(o.n), name, "-", fmt::format("{:.0f}", o.optimum), "-", "-", "-", "refused"});
          continue;
        }
        const double gap = (s.best_cost - o.optimum) / o.optimum;
        double evals = 0;
        for (const auto& r : s.runs) evals += static_cast<double>(r.result.evaluations);
        const double eps = s.mean_runtime_s > 0 ? evals / static_cast<double>(s.runs.size()) / s.mean_runtime_s : 0.0;
        rows.push_back({{"instance", o.name}, {"n", o.n}, {"solver", name}, {"best_cost", s.best_cost}, {"mean_cost", s.mean_cost},
                        {"optimum", o.optimum}, {"gap", gap}, {"mean_runtime_s", s.mean_runtime_s}, {"evaluations_per_s", eps},
                        {"termination", termination}, {"proven_optimal", s.proven_optimal}});
        table.row({o.name, std::to_string(o.n), name, fmt::format("{:.0f}", s.best_cost), fmt::format("{:.0f}", o.optimum),
                   fmt::format("{:.3f}", 100 * gap), fmt::format("{:.4f}", s.mean_runtime_s), fmt::format("{:.3g}", eps), termination});
      }
    }
    if (format == Format::Json) out.json({{"bench", rows}});
    else out.text += table.str();
  });
}

}  // namespace pickopt::cli
