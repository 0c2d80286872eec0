// pickopt bench: every chosen solver on the TSPLIB instances with proven optima (shared/data/tsplib),
// printing cost, gap to the optimum, runtime and evaluations per second. Figures, not pass/fail.
// Everything the user chose is checked before the first run (solver names, every --set against its solver's
// option table, instance names, the size limit), and a table that would be empty or all refusals is an error.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <map>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/text_io.hpp"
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

struct BenchOptions {
  std::string data = "../shared/data/tsplib";
  std::string solver_list = "nearest,2opt,oropt,ls,sa,aco-pso,bnb";
  std::string only;
  std::size_t max_n = 1002;
  std::size_t runs = 1;
  std::uint64_t seed = 1;
  double max_time = 10.0;
  std::vector<std::string> sets;
  Format format = Format::Table;
};

/// Largest --max-n: far above any TSPLIB instance with a proven optimum; the problem readers cap sizes themselves.
constexpr std::size_t kMaxBenchNodes = 100'000'000;

std::vector<Optimum> read_optima(const std::string& path) {
  const std::string text = read_text_file(path, "TSPLIB optima table", "shared/data/tsplib/optima.csv (see --data)");
  const auto lines = split_lines(text);
  std::vector<Optimum> out;
  for (std::size_t i = 1; i < lines.size(); ++i) {  // line 1 is the header name,type,n,optimum
    const int lineno = static_cast<int>(i + 1);
    if (trim(lines[i]).empty()) continue;
    const auto cells = split_trimmed(lines[i], ',');
    if (cells.size() != 4) throw InputError({path, lineno, ""}, lines[i], "expected 4 columns", "name,type,n,optimum");
    const std::size_t n = parse_unsigned(cells[2], {path, lineno, "n"}, 1, kMaxBenchNodes);
    const double optimum = parse_real(cells[3], {path, lineno, "optimum"}, 0, std::numeric_limits<double>::max());
    if (optimum <= 0) throw InputError({path, lineno, "optimum"}, cells[3], "a gap needs a positive optimum", "a tour length > 0");
    out.push_back({cells[0], n, optimum});
  }
  return out;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  for (const auto& item : split_trimmed(s, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

/// The --solvers names, each known to the registry.
std::vector<std::string> chosen_solvers(const std::string& list) {
  const auto names = split(list);
  if (names.empty()) throw InputError(option_where("--solvers"), list, "no solver named", "comma-separated solver names");
  std::vector<std::string> known;
  for (const auto& s : solvers::SolverRegistry::builtin().list()) known.push_back(s.name);
  for (const auto& name : names)
    if (std::find(known.begin(), known.end(), name) == known.end())
      throw InputError(option_where("--solvers"), name, "unknown solver", join(known) + suggest(name, known));
  return names;
}

/// --set solver.key=value grouped by solver; each solver in `names` is created with its settings, so an unknown
/// key or a bad value fails here, before any run.
std::map<std::string, Settings> chosen_settings(const std::vector<std::string>& sets, const std::vector<std::string>& names) {
  std::map<std::string, Settings> per_solver;
  for (const auto& s : sets) {
    Setting st = parse_setting(s, option_where("--set"));
    const auto dot = st.key.find('.');
    if (dot == std::string::npos || dot == 0)
      throw InputError(option_where("--set"), s, "expected solver.key=value", "e.g. sa.alpha=0.995");
    const std::string solver = st.key.substr(0, dot);
    if (std::find(names.begin(), names.end(), solver) == names.end())
      throw InputError(option_where("--set"), s, "the option is for a solver not in --solvers", join(names) + suggest(solver, names));
    st.key = st.key.substr(dot + 1);
    per_solver[solver].push_back(st);
  }
  for (const auto& name : names) solvers::SolverRegistry::builtin().create(name, per_solver[name]);
  return per_solver;
}

/// The optima rows to run: the --instances names (each must be in the table and within --max-n), else every
/// instance up to --max-n; never empty.
std::vector<Optimum> chosen_instances(const std::vector<Optimum>& optima, const std::string& only, std::size_t max_n,
                                      const std::string& table_path) {
  std::vector<std::string> known;
  for (const auto& o : optima) known.push_back(o.name);
  std::vector<Optimum> out;
  const auto wanted = split(only);
  for (const auto& name : wanted) {
    const auto it = std::find_if(optima.begin(), optima.end(), [&](const Optimum& o) { return o.name == name; });
    if (it == optima.end())
      throw InputError(option_where("--instances"), name, "unknown instance (not in " + table_path + ")",
                       join(known) + suggest(name, known));
    if (it->n > max_n)
      throw InputError(option_where("--instances"), name, fmt::format("the instance has {} nodes, more than --max-n {}", it->n, max_n),
                       fmt::format("--max-n {} or more", it->n));
    out.push_back(*it);
  }
  if (!wanted.empty()) return out;
  std::size_t smallest = std::numeric_limits<std::size_t>::max();
  for (const auto& o : optima) {
    smallest = std::min(smallest, o.n);
    if (o.n <= max_n) out.push_back(o);
  }
  if (out.empty())
    throw InputError(option_where("--max-n"), std::to_string(max_n), "no instance of " + table_path + " is this small",
                     optima.empty() ? std::string("a table with instances") : fmt::format("--max-n {} or more", smallest));
  return out;
}

nlohmann::json refused_row(const Optimum& o, const std::string& solver, const std::string& reason, Table& table) {
  table.row({o.name, std::to_string(o.n), solver, "-", fmt::format("{:.0f}", o.optimum), "-", "-", "-", "refused"});
  return {{"instance", o.name}, {"n", o.n}, {"solver", solver}, {"refused", reason}};
}

nlohmann::json result_row(const Optimum& o, const std::string& solver, const experiments::SolveSummary& s, Table& table) {
  const std::string termination = solvers::to_string(s.best().result.termination);
  const double gap = (s.best_cost - o.optimum) / o.optimum;
  double evals = 0;
  for (const auto& r : s.runs) evals += static_cast<double>(r.result.evaluations);
  const double eps = s.mean_runtime_s > 0 ? evals / static_cast<double>(s.runs.size()) / s.mean_runtime_s : 0.0;
  table.row({o.name, std::to_string(o.n), solver, fmt::format("{:.0f}", s.best_cost), fmt::format("{:.0f}", o.optimum),
             fmt::format("{:.3f}", 100 * gap), fmt::format("{:.4f}", s.mean_runtime_s), fmt::format("{:.3g}", eps), termination});
  return {{"instance", o.name}, {"n", o.n}, {"solver", solver}, {"best_cost", s.best_cost}, {"mean_cost", s.mean_cost},
          {"optimum", o.optimum}, {"gap", gap}, {"mean_runtime_s", s.mean_runtime_s}, {"evaluations_per_s", eps},
          {"termination", termination}, {"proven_optimal", s.proven_optimal}};
}

void run_bench(const BenchOptions& opt, Output& out) {
  const std::string table_path = (std::filesystem::path(opt.data) / "optima.csv").string();
  const auto names = chosen_solvers(opt.solver_list);
  auto per_solver = chosen_settings(opt.sets, names);
  const auto instances = chosen_instances(read_optima(table_path), opt.only, opt.max_n, table_path);
  nlohmann::json rows = nlohmann::json::array();
  Table table({"instance", "n", "solver", "cost", "optimum", "gap (%)", "runtime (s)", "evals/s", "termination"});
  std::size_t refused = 0;
  std::string first_refusal;
  for (const auto& o : instances) {
    experiments::ProblemSpec spec;
    spec.instance = (std::filesystem::path(opt.data) / (o.name + ".tsp")).string();
    const SequencingProblem problem = experiments::build_problem(spec, &out.warnings);
    for (const auto& name : names) {
      experiments::RunSpec run;
      run.solver = name;
      run.settings = per_solver[name];
      run.runs = opt.runs;
      run.seed = opt.seed;
      run.budget.max_time_s = opt.max_time;
      try {
        rows.push_back(result_row(o, name, experiments::solve_runs(problem, run), table));
      } catch (const InputError& e) {  // e.g. held-karp refusing a large n: a row that says so
        rows.push_back(refused_row(o, name, e.what(), table));
        if (refused++ == 0) first_refusal = e.what();
      }
    }
  }
  if (refused == rows.size())  // nothing was measured: an error, not a table of refusals
    throw InputError(option_where("--solvers"), opt.solver_list,
                     "every chosen solver refused every chosen instance (first: " + first_refusal + ")",
                     "solvers that accept these instances, or smaller instances (--instances, --max-n)");
  if (opt.format == Format::Json) out.json({{"bench", rows}});
  else out.text += table.str();
}
}  // namespace

void add_bench_command(CLI::App& app, Output& out) {
  auto* sub = app.add_subcommand("bench", "benchmark solvers on TSPLIB instances with proven optima (prints figures)");
  static BenchOptions opt;
  sub->add_option("--data", opt.data, "folder with the .tsp files and optima.csv")->capture_default_str();
  sub->add_option("--solvers", opt.solver_list, "comma-separated solver names")->capture_default_str();
  sub->add_option("--instances", opt.only, "comma-separated instance names (default: all in optima.csv up to --max-n)");
  add_integer_option(sub, "--max-n", opt.max_n, std::size_t{1}, kMaxBenchNodes, "largest instance size");
  add_integer_option(sub, "--runs", opt.runs, std::size_t{1}, experiments::kMaxRuns, "runs per solver and instance (seed, seed+1, ...)");
  add_seed_option(sub, "--seed", opt.seed, "master seed");
  add_real_option(sub, "--max-time", opt.max_time, 0, std::numeric_limits<double>::max(), "wall-time budget per run, s (0 = none)");
  sub->add_option("--set", opt.sets, "solver option solver.key=value (repeatable), e.g. sa.alpha=0.995");
  add_format_option(sub, opt.format);
  sub->callback([&out] { run_bench(opt, out); });
}

}  // namespace pickopt::cli
