#pragma once
// Shared plumbing of the pickopt subcommands: output formats, option binding and parsing helpers, the one error
// path for command-line (CLI11) errors.
//
// CLI11 only splits the command line here: it does no numeric conversion, range check or value check. Numbers,
// formats and output paths are bound as text and converted in the option's callback by the core parsers
// (pickopt/core/errors.hpp), so every bad value is one InputError naming the option, the value and what is allowed.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "pickopt/core/errors.hpp"
#include "pickopt/experiments/text_table.hpp"

namespace pickopt::cli {

enum class Format { Table, Json, Yaml };

/// Adds `--format json|table[|yaml]` to a subcommand (default table); an unknown format lists the allowed ones.
void add_format_option(CLI::App* sub, Format& format, bool allow_yaml = false);

/// Everything a command prints goes through here, so nothing is printed when a command fails midway.
/// Warnings (of readers and methods) are printed on stderr as `pickopt: warning: ...`, also when the command fails.
struct Output {
  std::string text;
  std::vector<std::string> warnings;
  void json(const nlohmann::json& j) { text += j.dump(2) + "\n"; }
  void line(const std::string& s) { text += s + "\n"; }
  void warn(const std::string& s) { warnings.push_back(s); }
};

/// Where an error in option `name` points: {"command line", 0, name}.
InputError::Where option_where(const std::string& name);

/// An option taking one value that `parse` converts (and stores); the value reaches `parse` as CLI11 read it,
/// and an InputError thrown there is the option's error. `type_name` and `default_text` are shown in --help.
CLI::Option* add_parsed_option(CLI::App* sub, const std::string& name, std::function<void(const std::string&)> parse,
                               const std::string& doc, const std::string& type_name, const std::string& default_text);

/// Integer option in [lo, hi] (no wrapping: "-5" for an unsigned field, overflow, "1e3" are refused); the range and
/// the default are shown in --help.
template <class T>
CLI::Option* add_integer_option(CLI::App* sub, const std::string& name, T& field, T lo, T hi, const std::string& doc) {
  static_assert(std::is_integral_v<T>);
  auto parse = [&field, name, lo, hi](const std::string& text) {
    if constexpr (std::is_unsigned_v<T>)
      field = static_cast<T>(parse_unsigned(text, option_where(name), static_cast<std::uint64_t>(lo), static_cast<std::uint64_t>(hi)));
    else
      field = static_cast<T>(parse_integer(text, option_where(name), static_cast<long long>(lo), static_cast<long long>(hi)));
  };
  const std::string range = std::is_unsigned_v<T> ? range_text(static_cast<std::uint64_t>(lo), static_cast<std::uint64_t>(hi))
                                                  : range_text(static_cast<long long>(lo), static_cast<long long>(hi));
  return add_parsed_option(sub, name, parse, doc + "; an integer " + range, "INT", std::to_string(field));
}

/// A seed: an unsigned 64-bit integer (negative values are refused, not wrapped).
CLI::Option* add_seed_option(CLI::App* sub, const std::string& name, std::uint64_t& field, const std::string& doc);

/// Finite real option in [lo, hi] (NaN and inf refused).
CLI::Option* add_real_option(CLI::App* sub, const std::string& name, double& field, double lo, double hi, const std::string& doc);
/// Finite real option > 0 (NaN, inf, 0 and negative values refused).
CLI::Option* add_positive_real_option(CLI::App* sub, const std::string& name, double& field, const std::string& doc);
/// Repeatable, comma-separated finite reals (e.g. --height 0.4,0.6 --height 0.8).
CLI::Option* add_real_list_option(CLI::App* sub, const std::string& name, std::vector<double>& field, const std::string& doc);

/// An output file option: the path is checked when the command line is read (before any work), so '', a directory
/// or a missing parent is an InputError at once; write it with pickopt::write_file_atomically.
CLI::Option* add_output_option(CLI::App* sub, const std::string& name, std::string& field, const std::string& doc);

/// The InputError for a CLI11 parse error (not --help / --version): unknown options and subcommands with the
/// nearest valid name, a missing required option, an option without its value, ... Every piece is echoed through
/// printable() by InputError.
InputError parse_error_as_input_error(const CLI::App& app, const CLI::ParseError& e);

/// did_you_mean(word, names) for a typo-sized word, "" for a huge one (the edit distance is quadratic in its length).
std::string suggest(const std::string& word, const std::vector<std::string>& names);

/// Write `text` to standard output and flush it; "" on success, else the system's reason (e.g. /dev/full, a
/// closed stdout).
std::string write_standard_output(const std::string& text);

/// Parse "a,b,c" of finite doubles for option `option` with exactly `count` values (0 = any count).
std::vector<double> parse_numbers_option(const std::string& text, const std::string& option, std::size_t count);

/// Aligned text table for people (the json format is the machine contract).
using Table = experiments::TextTable;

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
void add_objectives_command(CLI::App& app, Output& out);  // experiments/src/cmd_solve.cpp
void add_wear_command(CLI::App& app, Output& out);        // experiments/cli/cmd_wear.cpp
void add_energy_command(CLI::App& app, Output& out);      // experiments/cli/cmd_energy.cpp
void add_bench_command(CLI::App& app, Output& out);       // experiments/src/cmd_bench.cpp
void add_run_command(CLI::App& app, Output& out);         // experiments/src/cmd_run.cpp
void add_merge_command(CLI::App& app, Output& out);       // experiments/src/cmd_run.cpp
void add_report_command(CLI::App& app, Output& out);      // experiments/src/cmd_run.cpp
void add_validate_command(CLI::App& app, Output& out);    // experiments/cli/cmd_run.cpp
void add_tasks_command(CLI::App& app, Output& out);       // experiments/cli/cmd_run.cpp
void add_plot_command(CLI::App& app, Output& out);        // experiments/cli/cmd_plot.cpp
void add_plan_command(CLI::App& app, Output& out);        // experiments/cli/cmd_plan.cpp
void add_allocate_command(CLI::App& app, Output& out);    // experiments/cli/cmd_allocate.cpp

/// A sweep stopped by Ctrl-C: its finished rows are kept; the message says how to resume (exit code 130).
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What `pickopt` with no arguments runs (the embedded default experiment).
void run_default(Output& out);

}  // namespace pickopt::cli
