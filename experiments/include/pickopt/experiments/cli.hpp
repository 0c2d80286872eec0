#pragma once
// Shared plumbing of the pickopt subcommands: output formats, option parsing helpers, atomic file output.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace pickopt::cli {

enum class Format { Table, Json, Yaml };

/// Adds `--format json|table[|yaml]` to a subcommand (default table).
void add_format_option(CLI::App* sub, Format& format, bool allow_yaml = false);

/// Everything a command prints goes through here, so nothing is printed when a command fails midway.
struct Output {
  std::string text;
  void json(const nlohmann::json& j) { text += j.dump(2) + "\n"; }
  void line(const std::string& s) { text += s + "\n"; }
};

/// Write `contents` to `path` through a temporary file and rename, so a failure leaves no half-written file.
void write_file_atomically(const std::string& path, const std::string& contents);

/// Parse "a,b,c" of finite doubles for option `option` with exactly `count` values (0 = any count).
std::vector<double> parse_numbers_option(const std::string& text, const std::string& option, std::size_t count);

/// Simple aligned text table for people (the json format is the machine contract).
class Table {
 public:
  explicit Table(std::vector<std::string> header) : header_(std::move(header)) {}
  void row(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }
  std::string str() const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

// Subcommands; each adds itself to the app and sets a callback that fills `out`.
void add_robots_command(CLI::App& app, Output& out);
void add_fk_command(CLI::App& app, Output& out);
void add_ik_command(CLI::App& app, Output& out);
void add_workspace_command(CLI::App& app, Output& out);
void add_calibrate_command(CLI::App& app, Output& out);   // experiments/src/cmd_calibrate.cpp
void add_transform_command(CLI::App& app, Output& out);   // experiments/src/cmd_calibrate.cpp
void add_handeye_command(CLI::App& app, Output& out);     // experiments/src/cmd_handeye.cpp
void add_solve_command(CLI::App& app, Output& out);       // experiments/src/cmd_solve.cpp
void add_solvers_command(CLI::App& app, Output& out);     // experiments/src/cmd_solve.cpp
void add_bench_command(CLI::App& app, Output& out);       // experiments/src/cmd_bench.cpp
void add_run_command(CLI::App& app, Output& out);         // experiments/src/cmd_run.cpp

/// What `pickopt` with no arguments runs (the embedded default experiment).
void run_default(Output& out);

}  // namespace pickopt::cli
