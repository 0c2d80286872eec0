#include "pickopt/experiments/descriptor.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/sequencing.hpp"
#include "pickopt/core/text_io.hpp"
#include "pickopt/core/yaml_input.hpp"
#include "pickopt/experiments/cli.hpp"

namespace pickopt::embedded {
const std::map<std::string, std::string>& descriptor_files();  // generated from experiments/descriptors/*.yaml
}

namespace pickopt::experiments {
namespace {

// Descriptor reading on the shared YAML reader (core/yaml_input.hpp): guarded load, typed values, file:line.
struct Ctx : YamlReader {
  std::uint64_t count(const YAML::Node& n, const std::string& key, std::uint64_t min,
                      std::uint64_t max = std::numeric_limits<std::uint64_t>::max()) const {
    return YamlReader::count(n, key, min, max);
  }
  double number(const YAML::Node& n, const std::string& key) const { return real(n, key); }
};

std::string resolve(const std::string& base, const std::string& p) {
  const std::filesystem::path path(p);
  return path.is_absolute() ? p : (std::filesystem::path(base) / path).lexically_normal().string();
}

}  // namespace

ExperimentDescriptor parse_descriptor(const std::string& yaml_text, const std::string& source, const std::string& base_dir) {
  Ctx c{{source}};
  const YAML::Node root = load_yaml(yaml_text, source);
  c.only(root, {"name", "description", "problem", "seed", "reference", "entries", "budget"}, "");
  ExperimentDescriptor d;
  d.source = source;
  if (!root["name"]) throw InputError({source, 1, "name"}, "", "missing key", "the experiment's name");
  d.name = c.text(root["name"], "name");
  if (root["description"]) d.description = c.text(root["description"], "description");
  const YAML::Node prob = root["problem"];
  if (!prob) throw InputError({source, 1, "problem"}, "", "missing key", "instance, fruits or generate");
  c.only(prob, {"instance", "fruits", "generate", "metric", "start", "end"}, "problem");
  if (prob["instance"]) d.problem.instance = resolve(base_dir, c.text(prob["instance"], "problem.instance"));
  if (prob["fruits"]) d.problem.fruits = resolve(base_dir, c.text(prob["fruits"], "problem.fruits"));
  d.problem.where.source = c.at(prob, "problem");
  d.problem.where.source.key = "problem.instance/fruits/generate";
  if (const YAML::Node g = prob["generate"]) {
    c.only(g, {"fruits", "radius_m", "height_m", "seed"}, "problem.generate");
    if (!g["fruits"]) throw InputError(c.at(g, "problem.generate.fruits"), "", "missing key", "number of fruits >= 1");
    d.problem.generate_n = c.count(g["fruits"], "problem.generate.fruits", 1, max_problem_nodes());
    if (g["radius_m"]) {
      d.problem.radius_m = c.number(g["radius_m"], "problem.generate.radius_m");
      if (!(d.problem.radius_m > 0))
        throw InputError(c.at(g["radius_m"], "problem.generate.radius_m"), c.text(g["radius_m"], ""), "must be positive", "> 0 m");
    }
    if (g["height_m"]) d.problem.height_m = c.number(g["height_m"], "problem.generate.height_m");
    if (g["seed"]) d.problem.scene_seed = c.count(g["seed"], "problem.generate.seed", 0);
  }
  if (prob["metric"]) {
    d.problem.metric = c.text(prob["metric"], "problem.metric");
    d.problem.where.metric = c.at(prob["metric"], "problem.metric");
  }
  if (prob["start"]) {
    d.problem.start = c.text(prob["start"], "problem.start");
    d.problem.where.start = c.at(prob["start"], "problem.start");
  }
  if (prob["end"]) {
    d.problem.end = c.text(prob["end"], "problem.end");
    d.problem.where.end = c.at(prob["end"], "problem.end");
  }
  check_problem_spec(d.problem);  // sources, metric and end rule now, with the descriptor's lines
  const std::uint64_t seed = root["seed"] ? c.count(root["seed"], "seed", 0) : 1;
  solvers::Budget budget;
  if (const YAML::Node b = root["budget"]) {
    c.only(b, {"max_evaluations", "max_time_s"}, "budget");
    if (b["max_evaluations"]) budget.max_evaluations = c.count(b["max_evaluations"], "budget.max_evaluations", 0);
    if (b["max_time_s"]) budget.max_time_s = c.real(b["max_time_s"], "budget.max_time_s", 0.0);
  }
  const YAML::Node entries = root["entries"];
  if (!entries || !entries.IsSequence() || entries.size() == 0)
    throw InputError(entries ? c.at(entries, "entries") : InputError::Where{source, 1, "entries"}, "", "expected a non-empty list of solver entries",
                     "- {label: ..., solver: ..., runs: N, set: {key: value}}");
  const auto& registry = solvers::SolverRegistry::builtin();
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const YAML::Node e = entries[i];
    const std::string path = "entries[" + std::to_string(i) + "]";
    c.only(e, {"label", "solver", "runs", "set", "bound"}, path);
    ExperimentEntry entry;
    if (!e["solver"]) throw InputError(c.at(e, path + ".solver"), "", "missing key", registry.names());
    entry.run.solver = c.text(e["solver"], path + ".solver");
    try {
      registry.info(entry.run.solver);
    } catch (const InputError&) {
      throw InputError(c.at(e["solver"], path + ".solver"), entry.run.solver, "unknown solver", registry.names());
    }
    entry.label = e["label"] ? c.text(e["label"], path + ".label") : entry.run.solver;
    entry.run.runs = e["runs"] ? c.count(e["runs"], path + ".runs", 1, kMaxRuns) : 1;
    entry.run.seed = seed;
    entry.run.budget = budget;
    if (e["bound"]) entry.run.bound = c.boolean(e["bound"], path + ".bound");
    if (const YAML::Node set = e["set"]) {
      if (!set.IsMap()) throw InputError(c.at(set, path + ".set"), "", "expected a mapping of solver options", "{key: value}");
      for (const auto& kv : set) {
        const std::string k = kv.first.Scalar();
        entry.run.settings.push_back({k, c.text(kv.second, path + ".set." + k), {source, kv.first.Mark().line + 1, path + ".set." + k}});
      }
    }
    registry.create(entry.run.solver, entry.run.settings);  // validate options now, with their file and line
    d.entries.push_back(std::move(entry));
  }
  if (root["reference"]) {
    d.reference = c.text(root["reference"], "reference");
    bool found = false;
    std::string labels;
    for (const auto& e : d.entries) {
      found = found || e.label == d.reference;
      labels += (labels.empty() ? "" : ", ") + e.label;
    }
    if (!found) throw InputError(c.at(root["reference"], "reference"), d.reference, "no entry has this label", labels);
  }
  return d;
}

ExperimentDescriptor load_descriptor(const std::string& path) {
  return parse_descriptor(read_text_file(path, "experiment descriptor", "a readable YAML file", ""), path, std::filesystem::path(path).parent_path().string().empty() ? "." : std::filesystem::path(path).parent_path().string());
}

ExperimentDescriptor default_descriptor() {
  return parse_descriptor(embedded::descriptor_files().at("default"), "embedded:default.yaml");
}

ExperimentReport run_experiment(const ExperimentDescriptor& d) {
  ExperimentReport r;
  r.descriptor = d;
  const SequencingProblem problem = build_problem(d.problem, &r.warnings);
  r.instance = problem.name;
  r.n = problem.n;
  r.reference_cost = std::nan("");
  for (const auto& e : d.entries) {
    r.summaries.push_back(solve_runs(problem, e.run));
    if (e.label == d.reference) r.reference_cost = r.summaries.back().best_cost;
  }
  return r;
}

std::string report_table(const ExperimentReport& r) {
  const bool ref = std::isfinite(r.reference_cost);
  // Zhang et al. 2024 Tables 2-4 report SA's "cooling iteration times"; we show what we measure under our own
  // names: the temperature steps executed and the step at which the best was found (not the paper's column).
  bool cooling = false;
  for (const auto& s : r.summaries)
    for (const auto& run : s.runs) cooling = cooling || run.result.metrics.count("best_step");
  auto gap_text = [&](double cost) {
    const double g = 100.0 * (cost - r.reference_cost) / r.reference_cost;
    return fmt::format("{:.2f}", std::abs(g) < 5e-3 ? 0.0 : g);
  };
  std::vector<std::string> header{"method", "solver", "runs", "min", "mean", "std", "mean time (ms)"};
  if (cooling) {
    header.push_back("T steps (mean)");
    header.push_back("best at step (mean)");
  }
  if (ref) {
    header.push_back("gap min (%)");
    header.push_back("gap mean (%)");
  }
  header.push_back("proven");
  cli::Table table(header);
  for (std::size_t i = 0; i < r.summaries.size(); ++i) {
    const auto& s = r.summaries[i];
    std::vector<std::string> row{r.descriptor.entries[i].label, s.solver, std::to_string(s.runs.size()), fmt::format("{:.4f}", s.best_cost),
                                 fmt::format("{:.4f}", s.mean_cost), fmt::format("{:.4f}", s.std_cost),
                                 fmt::format("{:.3f}", 1e3 * s.mean_runtime_s)};
    if (cooling)
      for (const char* metric : {"temperature_steps", "best_step"}) {
        double sum = 0;
        std::size_t k = 0;
        for (const auto& run : s.runs)
          if (auto it = run.result.metrics.find(metric); it != run.result.metrics.end()) {
            sum += it->second;
            ++k;
          }
        row.push_back(k ? fmt::format("{:.1f}", sum / static_cast<double>(k)) : "");
      }
    if (ref) {
      row.push_back(gap_text(s.best_cost));
      row.push_back(gap_text(s.mean_cost));
    }
    row.push_back(s.proven_optimal ? "yes" : "");
    table.row(row);
  }
  std::string head = fmt::format("experiment {}: {}\nproblem {} (n = {})\n", r.descriptor.name, r.descriptor.description, r.instance, r.n);
  return head + table.str();
}

nlohmann::json report_rows(const ExperimentReport& r) {
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t i = 0; i < r.summaries.size(); ++i)
    for (const auto& run : r.summaries[i].runs) {
      const auto& res = run.result;
      nlohmann::json row{{"experiment", r.descriptor.name}, {"instance", r.instance}, {"n", r.n},
                         {"entry", r.descriptor.entries[i].label}, {"solver", r.summaries[i].solver}, {"seed", run.seed},
                         {"cost", res.cost}, {"runtime_s", res.runtime_s}, {"evaluations", res.evaluations},
                         {"termination", solvers::to_string(res.termination)}, {"proven_optimal", res.proven_optimal}};
      if (std::isfinite(r.reference_cost)) row["gap"] = (res.cost - r.reference_cost) / r.reference_cost;
      for (const auto& [k, v] : res.metrics) row["metrics." + k] = v;
      rows.push_back(std::move(row));
    }
  return rows;
}

}  // namespace pickopt::experiments
