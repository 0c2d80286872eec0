#pragma once
// Executes a run plan (run_model.hpp): a work queue over std::thread, one row per finished run, rows streamed
// to DIR/runs*.jsonl as they finish (one file per worker, O_APPEND, one write per row), the frozen plan written
// before anything runs (DIR/resolved.yaml, DIR/plan.jsonl, DIR/meta.json), DIR/runs.csv written atomically at
// the end. A run that throws is a failed row and the sweep goes on; a cancel flag (Ctrl-C) stops taking runs,
// abandons the runs it interrupts and keeps every finished row. Rows are identical (runtime_s aside) for any
// thread count or sharding: a run depends only on its resolved configuration.
#include <atomic>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pickopt/core/sequencing.hpp"
#include "pickopt/experiments/run_model.hpp"
#include "pickopt/experiments/task.hpp"

namespace pickopt::experiments {

/// The scenarios a set of runs needs, each built once (Task::prepare) before any run. InputError at the
/// descriptor's locations (start/end ids, files) and for a method that cannot take the scenario (asymmetric costs).
class ProblemSet {
 public:
  ProblemSet(const RunPlan& plan, const std::vector<std::size_t>& run_indices, std::vector<std::string>* warnings = nullptr);
  const Prepared& of(const PlannedRun& run) const;

 private:
  std::map<std::string, std::shared_ptr<const Prepared>> prepared_;
};

/// One run of `plan`: its row (`status` ok, or failed with `message`), or nullopt when `cancel` stopped it midway
/// (an abandoned run leaves no row, so --resume runs it again).
std::optional<nlohmann::json> execute_run(const RunPlan& plan, const PlannedRun& run, const Prepared& prepared,
                                          const std::atomic<bool>* cancel = nullptr);

struct RunnerOptions {
  std::string out_dir;       ///< empty: rows in memory only
  unsigned threads = 1;
  std::size_t shard = 0;     ///< this process takes the runs whose plan index % shards == shard
  std::size_t shards = 1;
  bool resume = false;       ///< skip runs with an ok row in out_dir
  bool retry_failed = false; ///< with resume: rerun runs whose rows are all failed
  const std::atomic<bool>* cancel = nullptr;
  std::string descriptor;    ///< what was run (file or embedded name), for meta.json and messages
  /// Called after every finished row (from the worker threads, serialised by the runner): for progress displays.
  std::function<void(const nlohmann::json& row)> on_row;
  bool write_csv = true;     ///< write DIR/runs.csv at the end (MPI: only rank 0, after every rank is done)
  bool write_plan = true;    ///< write the frozen plan (MPI: rank 0 does it with write_plan_files before the others start)
  std::string row_file_tag;  ///< extra tag in the row file names (MPI: ".r<rank>") so that processes never share a file
};

enum class RunAction { Run, SkipDone, SkipFailed, Rerun, OtherShard };
std::string to_string(RunAction a);

struct RunSelection {
  std::vector<RunAction> action;  ///< one per planned run
  std::size_t count(RunAction a) const;
  std::vector<std::size_t> to_execute() const;  ///< Run and Rerun, in plan order
};

/// What this process would do with each run. InputError (key --out / --resume) when out_dir holds a different
/// experiment (the differing keys are listed) or, without --resume, rows of this plan already.
RunSelection select_runs(const RunPlan& plan, const RunnerOptions& options);

struct SweepOutcome {
  RunSelection selection;
  std::vector<nlohmann::json> rows;  ///< rows of the runs finished now, in plan order
  std::size_t finished = 0, failed = 0, abandoned = 0;
  bool cancelled = false;
  std::vector<std::string> warnings;
};

/// Run this process's share of the plan. Throws InputError before any run for bad input (see select_runs,
/// ProblemSet); InfeasibleError when a row cannot be written.
SweepOutcome run_sweep(const RunPlan& plan, const RunnerOptions& options);

/// The frozen plan in options.out_dir: resolved.yaml, plan.jsonl, meta.json (with `to_run` runs of this session).
void write_plan_files(const RunPlan& plan, const RunnerOptions& options, std::size_t to_run);

/// Every row in DIR (all runs*.jsonl), one per run id — its first ok row, else its last failed one — in the
/// order of DIR/plan.jsonl. `torn` counts lines that do not parse (a write cut by a kill) and are skipped.
std::vector<nlohmann::json> read_rows(const std::string& dir, std::size_t* torn = nullptr);

/// Join the outputs of shards (or any runs of one plan) into `out_dir`: duplicates removed by run id, every
/// directory checked to hold the same resolved experiment. Returns the number of rows written.
std::size_t merge_outputs(const std::vector<std::string>& dirs, const std::string& out_dir);

/// Rows as CSV (RFC 4180 quoting): run_id, status, message, seed, task, experiment, entry, solver, repetition
/// first, then every other column in name order.
std::string rows_csv(const std::vector<nlohmann::json>& rows);

/// pickopt version, git commit and dirty flag, compiler, flags and build type (experiments/CMakeLists.txt).
nlohmann::json build_info();

}  // namespace pickopt::experiments
