#pragma once
// Descriptor runs shared by the experiment tests: a descriptor text through the runner, and rows without their
// run times (for comparisons across thread counts and runs).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pickopt/experiments/descriptor.hpp"
#include "pickopt/experiments/run_model.hpp"
#include "pickopt/experiments/runner.hpp"

namespace pickopt::experiments::test_support {

/// The rows of a descriptor text ("t.yaml", relative paths against ".") run on `threads` threads.
inline std::vector<nlohmann::json> run_text(const std::string& text, unsigned threads = 1, const std::vector<std::string>& overrides = {}) {
  RunnerOptions o;
  o.threads = threads;
  return run_sweep(make_plan(parse_descriptor(text, "t.yaml", ".", overrides)), o).rows;
}

/// The rows with runtime_s removed.
inline nlohmann::json without_runtime(std::vector<nlohmann::json> rows) {
  for (auto& r : rows) r.erase("runtime_s");
  return rows;
}

}  // namespace pickopt::experiments::test_support
