#pragma once
// Declarative experiment descriptors (YAML): a task, its scenario, several method entries, optional sweeps over
// any method option or scenario parameter, a reference entry for gaps. A descriptor expands into a frozen plan of
// fully resolved runs (run_model.hpp); the runner executes it (runner.hpp) and reports summarise the rows.
//
//   name: zhang2024-table2
//   task: sequence                  # sequence (default) | calibrate | handeye | workspace (task.hpp, tasks.cpp)
//   problem: {generate: {fruits: 20, radius_m: 0.8, height_m: 0.6, seed: 2024}, metric: 2d, end: closed}
//   seed: 1                         # master seed: run streams are Rng::for_run(seed, run id hash)
//   outputs: {trace: true, route: true}               # optional extra row fields (moves: true for the moves task)
//   sweep: {grid: {problem.generate.seed: [1, 2]}}    # optional, crossed with every entry's own sweep
//   entries:
//     - label: SA
//       solver: sa                                    # `method:` for the other tasks
//       set: {Tf: 0.02, alpha: 0.9, M: 100}           # base options (defaults fill the rest)
//       sweep:
//         grid: {Ts: [100, 1000], stagnation: [0, 9]} # Cartesian product
//         zip: {...}                                  # equal-length lists, taken together
//         list: [{Ts: 5, M: 10}, ...]                 # explicit points
//         repetitions: 10                             # or `runs: 10` on the entry
//
// Sweep keys are the entry's method options (Ts, M, ...) or the task's scenario parameters with the prefix
// "problem." (`pickopt validate --keys` lists them; e.g. problem.generate.fruits, problem.synthetic.noise_m).
// Every problem found is reported at once (InputErrors), each with file:line, key, bad value and what is allowed.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pickopt/experiments/problem_source.hpp"
#include "pickopt/experiments/solve_runs.hpp"
#include "pickopt/experiments/task.hpp"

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
  RunSpec run;                     ///< method (run.solver: the solver or method name), base settings, runs =
                                   ///< repetitions, master seed, budget, bound
  std::vector<SweepPoint> points;  ///< top-level sweep x the entry's own; one empty point when nothing is swept
  InputError::Where where;         ///< the entry's line
};

struct ExperimentDescriptor {
  std::string name;
  std::string description;
  std::string source;  ///< file or "embedded:default.yaml"
  std::string base_dir = ".";
  std::string task = "sequence";
  Scenario scenario;  ///< resolved (ScenarioSchema::resolve)
  std::vector<ExperimentEntry> entries;
  std::string reference;  ///< label of the entry whose best cost is the reference for gaps ("" = none)
  bool trace = false;     ///< outputs.trace: rows carry the convergence trace
  bool route = false;     ///< outputs.route: rows carry the route (labels and coordinates)
  bool moves = false;     ///< outputs.moves: rows of the moves task carry every move's values
  const Task& task_impl() const;
};

/// Several input problems found in one pass; what() lists them all, one per line, where() is the first's.
class InputErrors : public InputError {
 public:
  explicit InputErrors(std::vector<InputError> errors);
  const char* what() const noexcept override { return text_.c_str(); }
  const std::vector<InputError>& errors() const noexcept { return errors_; }

 private:
  std::vector<InputError> errors_;
  std::string text_;
};

/// Collects InputErrors so that a descriptor's problems are reported together.
class ErrorCollector {
 public:
  /// Run `f`; an InputError it throws is kept (every one of an InputErrors). Returns false when it threw.
  template <class F>
  bool check(F&& f) {
    try {
      f();
      return true;
    } catch (const InputErrors& e) {
      for (const auto& x : e.errors()) errors_.push_back(x);
    } catch (const InputError& e) {
      errors_.push_back(e);
    }
    return false;
  }
  bool empty() const { return errors_.empty(); }
  /// Throws InputErrors (or the single InputError) when any was collected.
  void throw_if_any() const;

 private:
  std::vector<InputError> errors_;
};


/// Parse a descriptor; InputError names the file, line and key (did-you-mean for typos). Relative paths resolve
/// against `base_dir`.
///
/// `overrides` are `key=value` texts (the command line's `sweep.grid.alpha=[0.9,0.99]`, `entries.SA.set.M=100`,
/// `problem.generate.fruits=30`, `seed=3`) applied to the document before it is read: the key path is the
/// descriptor's own (entries by label, solver/method name or index), the value YAML. A path that does not fit the
/// document is an InputError naming the override; errors in an overridden value name the override.
ExperimentDescriptor parse_descriptor(const std::string& yaml_text, const std::string& source, const std::string& base_dir = ".",
                                      const std::vector<std::string>& overrides = {});
/// A descriptor file, or a shipped one by name: "embedded:zhang2024_table2" (also a bare shipped name when no
/// such file exists).
ExperimentDescriptor load_descriptor(const std::string& path, const std::vector<std::string>& overrides = {});
/// The embedded default descriptor (experiments/descriptors/default.yaml).
ExperimentDescriptor default_descriptor();
/// Names of the shipped descriptors (experiments/descriptors/*.yaml, embedded at build time).
std::vector<std::string> shipped_descriptors();

}  // namespace pickopt::experiments
