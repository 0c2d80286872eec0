#pragma once
// Reports over run rows (runner.hpp): groups of rows with min, mean, standard deviation (n - 1), median, count
// and failed count of every numeric metric; JSON (the contract), CSV, plain text, Markdown and LaTeX tables,
// and Zhang et al. 2024 Tables 2-4's layout (min / mean / std of the traversal distance, mean temperature steps).
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pickopt/experiments/run_model.hpp"
#include "pickopt/experiments/text_table.hpp"

namespace pickopt::experiments {

struct MetricSummary {
  double min = 0, mean = 0, std = 0, median = 0;
  std::size_t count = 0;
};

struct GroupSummary {
  nlohmann::json key;                            ///< group column -> value (columns a row lacks are left out)
  std::size_t count = 0;                         ///< ok rows (the statistics are over these)
  std::size_t failed = 0;                        ///< failed rows
  std::map<std::string, MetricSummary> metrics;  ///< numeric metric -> summary over the ok rows having it
};

/// Numeric metric columns of the rows (cost, runtime_s, evaluations first, then by name); configuration columns
/// (options.*, problem.*, seed, repetition, n) are not metrics.
std::vector<std::string> metric_columns(const std::vector<nlohmann::json>& rows);

/// entry, then every options.* / problem.* column whose value varies within some entry (the swept keys).
std::vector<std::string> default_group_columns(const std::vector<nlohmann::json>& rows);

/// Each requested key as a row column: the exact column, or the one column ending in ".key" (Ts -> options.Ts);
/// InputError at --group-by with the nearest column for a typo.
std::vector<std::string> resolve_group_columns(const std::vector<nlohmann::json>& rows, const std::vector<std::string>& keys);

/// Groups in order of first appearance in `rows`.
std::vector<GroupSummary> summarize(const std::vector<nlohmann::json>& rows, const std::vector<std::string>& group_columns);

/// {"groups": [{"key": {...}, "count": N, "failed": F, "metrics": {"cost": {"min", "mean", "std", "median"}, ...}}, ...]}
nlohmann::json groups_json(const std::vector<GroupSummary>& groups);
/// One line per group: key columns, count, failed, then <metric>.min/.mean/.std/.median for every metric.
std::string groups_csv(const std::vector<GroupSummary>& groups, const std::vector<std::string>& group_columns);
/// For people: key columns, runs, failed, cost min/mean/std/median, mean time; the SA columns when present.
/// `zhang`: Zhang Tables 2-4's quantities (min/mean/std of the cost, mean temperature steps executed, mean step
/// of the best, mean time) under names that say what they are.
TextTable groups_table(const std::vector<GroupSummary>& groups, const std::vector<std::string>& group_columns, bool zhang = false);

/// One "mean ± std" column per metric (rows lacking a metric leave its cell empty), for tasks whose rows have
/// no single cost (calibrate, handeye, workspace) or for --metrics.
TextTable metrics_table(const std::vector<GroupSummary>& groups, const std::vector<std::string>& group_columns,
                        const std::vector<std::string>& metrics);

/// The solver benchmark (`pickopt bench`, descriptor tsplib_benchmark): per instance and entry the runs, failed,
/// best and mean cost, the proven optimum and the best run's gap_to_optimum, the smallest certified lower bound and
/// the best gap_to_bound, mean time and evaluations per second. Gaps in percent (core/gap.hpp).
TextTable bench_table(const std::vector<nlohmann::json>& rows);

/// Ma et al. 2023 Tables 4-6's layout for plan rows with a per-round table (multi-weight methods): per run its
/// `group_columns`, then one line per round: round, fruit, the round's weighted value and the running total.
/// InputError at --layout when no ok row has rounds.
TextTable rounds_table(const std::vector<nlohmann::json>& rows, const std::vector<std::string>& group_columns);

/// The table `pickopt run` prints without --out (and `pickopt` with no arguments): one line per entry and sweep
/// point, min / mean / std, mean time, SA temperature steps, gaps to the reference entry's best, proven.
std::string sweep_table(const RunPlan& plan, const std::vector<nlohmann::json>& rows);

}  // namespace pickopt::experiments
