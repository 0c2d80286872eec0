#pragma once
// The run model: a descriptor expands into a frozen plan of fully resolved runs. A run is its task, its scenario
// with every generator parameter, its solver with the effective options after defaults, its repetition index and
// the master seed; its id is a stable hash (FNV-1a 64, 16 hex digits) of that configuration as canonical JSON
// (sorted keys, no spaces), and its random stream is Rng::for_run(master seed, that hash) — so two master seeds
// or two sweep points never share a stream, and a run's result does not depend on order, threads or shards.
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "pickopt/core/options.hpp"
#include "pickopt/experiments/descriptor.hpp"

namespace pickopt::experiments {

struct PlannedRun {
  std::size_t index = 0;     ///< position in the plan (sharding: index % N == i)
  std::string id;            ///< run id: hex of `stream`
  std::uint64_t stream = 0;  ///< FNV-1a 64 of config.dump()
  nlohmann::json config;     ///< the canonical resolved configuration
  std::size_t entry = 0;     ///< index into the descriptor's entries
  std::size_t point = 0;     ///< index into the entry's sweep points
  std::size_t repetition = 0;
  Scenario scenario;         ///< the resolved scenario, with the descriptor's locations for errors
  Settings settings;         ///< effective options (every option of the solver), with their locations
};

struct RunPlan {
  ExperimentDescriptor descriptor;
  nlohmann::json resolved;        ///< the resolved descriptor (DIR/resolved.yaml): what --resume compares
  std::vector<PlannedRun> runs;   ///< entries x points x repetitions, in this order
};

/// FNV-1a 64-bit hash of `bytes`.
std::uint64_t fnv1a64(std::string_view bytes);
/// 16 lower-case hex digits.
std::string hex64(std::uint64_t v);

/// Expand and validate a descriptor: every swept value is checked (method options with their ranges and
/// cross-field rules, scenario parameters) with its file:line, before anything runs, and every problem found is
/// reported (InputErrors). Scenarios are not built here (see ProblemSet in runner.hpp).
RunPlan make_plan(const ExperimentDescriptor& d);

/// The resolved configuration as flat row columns: task, experiment, entry, solver|method, repetition, options.<name>,
/// problem.<path> (e.g. problem.generate.fruits).
nlohmann::json config_columns(const nlohmann::json& config);

/// Key paths (a.b[2].c) whose values differ between two JSON documents, with "old -> new" texts; at most `limit`.
std::vector<std::string> json_differences(const nlohmann::json& before, const nlohmann::json& after, std::size_t limit = 20);

/// JSON to YAML (block style; strings double-quoted so that yaml_to_json gives the same document back).
std::string json_to_yaml(const nlohmann::json& j, const std::string& header_comment = "");
/// A YAML document written by json_to_yaml back to JSON (quoted scalars are strings, plain ones JSON values).
nlohmann::json yaml_to_json(const std::string& yaml_text, const std::string& source);

}  // namespace pickopt::experiments
