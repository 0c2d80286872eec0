#pragma once
// The one way a command runs a descriptor (cmd_run.cpp): `pickopt run`, the no-argument default and `pickopt bench`
// (which builds its descriptor from options) share plan, shards, MPI, progress, Ctrl-C, rows and the failure policy.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pickopt/experiments/cli.hpp"
#include "pickopt/experiments/descriptor.hpp"
#include "pickopt/experiments/run_model.hpp"

namespace pickopt::cli {

struct RunArgs {
  std::string file, out_dir, rows_out, shard_text;
  std::vector<std::string> overrides;  ///< key=value in the descriptor's own key paths
  unsigned threads = 1;
  bool resume = false, retry_failed = false, dry_run = false, quiet = false;
  Format format = Format::Table;
  std::string resume_command;  ///< how to resume, for the Ctrl-C message (default: pickopt run FILE --out DIR ... --resume)
};

/// An output directory option: '' refused, an existing path must be a directory, a new one needs an existing parent.
CLI::Option* add_directory_option(CLI::App* sub, const std::string& name, std::string& field, const std::string& doc);

/// The table printed after the runs (default: experiments::sweep_table).
using SweepTableFn = std::function<std::string(const experiments::RunPlan&, const std::vector<nlohmann::json>&)>;

/// Plan `d`, run it as `a` says and print its table (or JSON). Runs that fail are rows; when every run of this
/// session failed it is an InfeasibleError (exit 3) naming the first message, the rows kept.
void run_descriptor(const experiments::ExperimentDescriptor& d, const RunArgs& a, Output& out, const SweepTableFn& table = {});

}  // namespace pickopt::cli
