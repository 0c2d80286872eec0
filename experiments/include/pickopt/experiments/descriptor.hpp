#pragma once
// Declarative experiment descriptors (YAML): one problem (scenario), several solver entries, optional sweeps over
// any solver option or scenario parameter, a reference entry for gaps. A descriptor expands into a frozen plan of
// fully resolved runs (run_model.hpp); the runner executes it (runner.hpp) and reports summarise the rows.
//
//   name: zhang2024-table2
//   problem: {generate: {fruits: 20, radius_m: 0.8, height_m: 0.6, seed: 2024}, metric: 2d, end: closed}
//   seed: 1                         # master seed: run streams are Rng::for_run(seed, run id hash)
//   sweep: {grid: {problem.generate.seed: [1, 2]}}    # optional, crossed with every entry's own sweep
//   entries:
//     - label: SA
//       solver: sa
//       set: {Tf: 0.02, alpha: 0.9, M: 100}           # base options (defaults fill the rest)
//       sweep:
//         grid: {Ts: [100, 1000], stagnation: [0, 9]} # Cartesian product
//         zip: {...}                                  # equal-length lists, taken together
//         list: [{Ts: 5, M: 10}, ...]                 # explicit points
//         repetitions: 10                             # or `runs: 10` on the entry
//
// Sweep keys are the entry's solver options (Ts, M, ...) or scenario parameters (problem.generate.fruits,
// problem.generate.radius_m, problem.generate.height_m, problem.generate.seed, problem.metric, problem.start,
// problem.end, problem.instance, problem.fruits).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pickopt/experiments/problem_source.hpp"
#include "pickopt/experiments/solve_runs.hpp"

namespace pickopt::experiments {

/// One swept value: the key path, its text as written, and where it was written.
struct SweepValue {
  std::string key;
  std::string value;
  InputError::Where where;
};
using SweepPoint = std::vector<SweepValue>;

/// Most runs one plan may hold (entries x points x repetitions); more is refused before anything runs.
inline constexpr std::size_t kMaxPlanRuns = 1'000'000;

struct ExperimentEntry {
  std::string label;
  RunSpec run;                     ///< solver, base settings, runs = repetitions, master seed, budget, bound
  std::vector<SweepPoint> points;  ///< top-level sweep x the entry's own; one empty point when nothing is swept
  InputError::Where where;         ///< the entry's line
};

struct ExperimentDescriptor {
  std::string name;
  std::string description;
  std::string source;  ///< file or "embedded:default.yaml"
  std::string base_dir = ".";
  ProblemSpec problem;
  std::vector<ExperimentEntry> entries;
  std::string reference;  ///< label of the entry whose best cost is the reference for gaps ("" = none)
};

/// The scenario keys a sweep may set (problem.generate.fruits, ...).
const std::vector<std::string>& scenario_keys();

/// Set one scenario parameter from text (a descriptor value or a swept value): InputError at `where` for a bad
/// value, with the allowed range. Relative file paths resolve against `base_dir`.
void set_scenario_value(ProblemSpec& spec, const std::string& key, const std::string& value,
                        const InputError::Where& where, const std::string& base_dir);

/// Build the solver from `settings` (ranges, choices, unknown keys at each setting's line); a rule between
/// options that names no line (e.g. Ts > Tf) is reported at the setting of its key, else at `fallback`.
void check_solver_settings(const std::string& solver, const Settings& settings, const InputError::Where& fallback);

/// Parse a descriptor; InputError names the file, line and key (did-you-mean for typos). Relative paths resolve
/// against `base_dir`.
ExperimentDescriptor parse_descriptor(const std::string& yaml_text, const std::string& source, const std::string& base_dir = ".");
/// A descriptor file, or a shipped one by name: "embedded:zhang2024_table2" (also a bare shipped name when no
/// such file exists).
ExperimentDescriptor load_descriptor(const std::string& path);
/// The embedded default descriptor (experiments/descriptors/default.yaml).
ExperimentDescriptor default_descriptor();
/// Names of the shipped descriptors (experiments/descriptors/*.yaml, embedded at build time).
std::vector<std::string> shipped_descriptors();

}  // namespace pickopt::experiments
