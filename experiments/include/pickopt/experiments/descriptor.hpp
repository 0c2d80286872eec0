#pragma once
// Declarative experiment descriptors (YAML): one problem, several solver entries, a reference entry for
// gaps. Every run flattens to one row; the report is a table (people) or JSON rows (machines).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pickopt/experiments/problem_source.hpp"
#include "pickopt/experiments/solve_runs.hpp"

namespace pickopt::experiments {

struct ExperimentEntry {
  std::string label;
  RunSpec run;
};

struct ExperimentDescriptor {
  std::string name;
  std::string description;
  std::string source;  ///< file or "embedded:default"
  ProblemSpec problem;
  std::vector<ExperimentEntry> entries;
  std::string reference;  ///< label of the entry whose best cost is the reference for gaps ("" = none)
};

/// Parse a descriptor; InputError names the file, line and key. Relative paths resolve against `base_dir`.
ExperimentDescriptor parse_descriptor(const std::string& yaml_text, const std::string& source, const std::string& base_dir = ".");
ExperimentDescriptor load_descriptor(const std::string& path);
/// The embedded default descriptor (experiments/descriptors/default.yaml).
ExperimentDescriptor default_descriptor();

struct ExperimentReport {
  ExperimentDescriptor descriptor;
  std::string instance;
  std::size_t n = 0;
  std::vector<SolveSummary> summaries;  ///< one per entry
  double reference_cost = 0;            ///< NaN when no reference
  std::vector<std::string> warnings;    ///< plausibility warnings of the problem's readers
};

ExperimentReport run_experiment(const ExperimentDescriptor& d);
std::string report_table(const ExperimentReport& r);
/// One flat row per run (entry, solver, seed, cost, runtime_s, evaluations, termination, gap, metrics.*).
nlohmann::json report_rows(const ExperimentReport& r);

}  // namespace pickopt::experiments
