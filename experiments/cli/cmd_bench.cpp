// pickopt bench: the TSPLIB solver benchmark (descriptor experiments/descriptors/tsplib_benchmark.yaml) built from
// options and run by the one runner (run_command.hpp): every chosen solver on the instances with proven optima
// (shared/data/tsplib/optima.csv), each row with gap_to_optimum and gap_to_bound. Figures, not pass/fail.
// The options are checked before the first run (solver names, every --set against its solver's option table,
// instance names, the size limit); runs that fail are rows, as in `pickopt run`, and a table with no measured run is
// an error.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <map>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/text_io.hpp"
#include "pickopt/experiments/cli.hpp"
#include "pickopt/experiments/problem_source.hpp"
#include "pickopt/experiments/report.hpp"
#include "pickopt/experiments/solve_runs.hpp"
#include "run_command.hpp"

namespace pickopt::cli {
namespace {
using nlohmann::json;

struct BenchOptions {
  std::string data = "../shared/data/tsplib";
  std::string solver_list = "nearest,2opt,oropt,ls,sa,aco-pso,bnb";
  std::string only;
  std::size_t max_n = 1002;
  std::size_t runs = 1;
  std::uint64_t seed = 1;
  double max_time = 10.0;
  std::vector<std::string> sets;
  RunArgs run;  ///< --out, --threads, --resume, --quiet, --format
};

/// Largest --max-n: far above any TSPLIB instance with a proven optimum; the problem readers cap sizes themselves.
constexpr std::size_t kMaxBenchNodes = 100'000'000;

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
  const auto known = solvers::SolverRegistry::builtin().name_list();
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
std::vector<experiments::TourOptimum> chosen_instances(const std::vector<experiments::TourOptimum>& optima, const std::string& only,
                                                       std::size_t max_n, const std::string& table_path) {
  std::vector<std::string> known;
  for (const auto& o : optima) known.push_back(o.name);
  std::vector<experiments::TourOptimum> out;
  const auto wanted = split(only);
  for (const auto& name : wanted) {
    const auto it = std::find_if(optima.begin(), optima.end(), [&](const auto& o) { return o.name == name; });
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

/// The benchmark descriptor (tsplib_benchmark.yaml's shape) for the chosen options, as a JSON document (YAML reads it).
json bench_document(const BenchOptions& opt, const std::vector<std::string>& names, const std::map<std::string, Settings>& per_solver,
                    const std::vector<experiments::TourOptimum>& instances) {
  json paths = json::array();
  for (const auto& o : instances) paths.push_back((std::filesystem::path(opt.data) / (o.name + ".tsp")).string());
  json entries = json::array();
  for (const auto& name : names) {
    json e{{"solver", name}, {"runs", opt.runs}, {"bound", true}};
    const auto it = per_solver.find(name);
    if (it != per_solver.end())
      for (const auto& s : it->second) e["set"][s.key] = s.value;
    entries.push_back(e);
  }
  json doc{{"name", "tsplib-benchmark"},
           {"description", "pickopt bench: solvers on TSPLIB instances with proven optima"},
           {"problem", {{"instance", paths.front()}, {"end", "closed"}}},
           {"seed", opt.seed},
           {"budget", {{"max_time_s", opt.max_time}}},
           {"entries", entries}};
  if (paths.size() > 1) doc["sweep"] = {{"grid", {{"problem.instance", paths}}}};
  return doc;
}

void run_bench(const BenchOptions& opt, Output& out) {
  const std::string table_path = (std::filesystem::path(opt.data) / "optima.csv").string();
  const auto names = chosen_solvers(opt.solver_list);
  const auto per_solver = chosen_settings(opt.sets, names);
  const auto instances = chosen_instances(experiments::read_tour_optima(table_path), opt.only, opt.max_n, table_path);
  const auto d = experiments::parse_descriptor(bench_document(opt, names, per_solver, instances).dump(), "pickopt bench (built from its options)");
  RunArgs a = opt.run;
  a.resume_command = "the same pickopt bench command with --resume";
  run_descriptor(d, a, out, [](const experiments::RunPlan& plan, const std::vector<json>& rows) {
    return fmt::format("experiment {}: {}\n", plan.descriptor.name, plan.descriptor.description) + experiments::bench_table(rows).str() +
           "gaps: (cost - reference) / reference; optimum from optima.csv, lower bound certified (1-tree); best run's gap shown\n";
  });
}
}  // namespace

void add_bench_command(CLI::App& app, Output& out) {
  auto* sub = app.add_subcommand("bench", "benchmark solvers on TSPLIB instances with proven optima (the tsplib_benchmark descriptor; prints figures)");
  static BenchOptions opt;
  sub->add_option("--data", opt.data, "folder with the .tsp files and optima.csv")->capture_default_str();
  sub->add_option("--solvers", opt.solver_list, "comma-separated solver names")->capture_default_str();
  sub->add_option("--instances", opt.only, "comma-separated instance names (default: all in optima.csv up to --max-n)");
  add_integer_option(sub, "--max-n", opt.max_n, std::size_t{1}, kMaxBenchNodes, "largest instance size");
  add_integer_option(sub, "--runs", opt.runs, std::size_t{1}, experiments::kMaxRuns, "runs per solver and instance (streams 0, 1, ... of the seed)");
  add_seed_option(sub, "--seed", opt.seed, "master seed");
  add_real_option(sub, "--max-time", opt.max_time, 0, std::numeric_limits<double>::max(), "wall-time budget per run, s (0 = none)");
  sub->add_option("--set", opt.sets, "solver option solver.key=value (repeatable), e.g. sa.alpha=0.995");
  add_directory_option(sub, "--out", opt.run.out_dir, "write the run directory (rows as they finish, plan, meta; pickopt report DIR)");
  add_integer_option(sub, "--threads", opt.run.threads, 1u, 1024u, "worker threads (rows do not depend on it; runtimes do)");
  sub->add_flag("--resume", opt.run.resume, "with --out: skip the runs that have an ok row there");
  sub->add_flag("--quiet", opt.run.quiet, "no progress display on stderr");
  add_format_option(sub, opt.run.format);
  sub->callback([&out] { run_bench(opt, out); });
}

}  // namespace pickopt::cli
