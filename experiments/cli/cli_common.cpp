// Shared plumbing of the subcommands (cli.hpp): text-bound options converted by the core parsers, CLI11 errors as
// InputErrors, checked stdout.
#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/file_output.hpp"
#include "pickopt/core/options.hpp"
#include "pickopt/core/text_io.hpp"
#include "pickopt/experiments/cli.hpp"

namespace pickopt::cli {
namespace {

struct FormatName {
  const char* name;
  Format format;
};
constexpr FormatName kFormats[] = {{"table", Format::Table}, {"json", Format::Json}, {"yaml", Format::Yaml}};

std::string join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : separator) + s;
  return out;
}

// The subcommand the user selected (the app itself when none): errors and suggestions are about its options.
const CLI::App* active_command(const CLI::App& app) {
  const CLI::App* a = &app;
  while (!a->get_subcommands().empty()) a = a->get_subcommands().front();
  return a;
}

// "pickopt solve": the root's own name is argv[0], a path, so it is spelled out.
std::string command_path(const CLI::App* a) {
  std::string path;
  for (; a->get_parent() != nullptr; a = a->get_parent()) path = " " + a->get_name() + path;
  return "pickopt" + path;
}

std::string see_help(const CLI::App* a) { return "see '" + command_path(a) + " --help'"; }

std::vector<std::string> option_names(const CLI::App* a) {
  std::vector<std::string> names;
  for (const CLI::Option* o : a->get_options()) {
    for (const auto& l : o->get_lnames()) names.push_back("--" + l);
    for (const auto& s : o->get_snames()) names.push_back("-" + s);
  }
  return names;
}

std::vector<std::string> subcommand_names(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* s : app.get_subcommands([](const CLI::App*) { return true; })) names.push_back(s->get_name());
  return names;
}

// The first argument nobody took, and the command it was left over in (deepest first).
InputError extra_argument_error(const CLI::App& app) {
  std::vector<const CLI::App*> chain{&app};
  while (!chain.back()->get_subcommands().empty()) chain.push_back(chain.back()->get_subcommands().front());
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
    const auto left = (*it)->remaining(false);
    if (left.empty()) continue;
    const std::string arg = left.front();
    const CLI::App* cmd = *it;
    if (arg.size() > 1 && arg[0] == '-') {
      const std::string name = arg.substr(0, arg.find('='));
      return InputError({"command line", 0, ""}, name, "unknown option of '" + command_path(cmd) + "'",
                        "the options in '" + command_path(cmd) + " --help'" + suggest(name, option_names(cmd)));
    }
    if (cmd == &app && app.get_subcommands().empty()) {
      const auto names = subcommand_names(app);
      return InputError({"command line", 0, ""}, arg, "unknown subcommand", join(names, ", ") + suggest(arg, names));
    }
    return InputError({"command line", 0, ""}, arg, "unexpected argument for '" + command_path(cmd) + "'", see_help(cmd));
  }
  return InputError({"command line", 0, ""}, "", "unexpected arguments", see_help(active_command(app)));
}

// A required option that was not given, named by the option itself (CLI11's text has no usage hint).
InputError required_error(const CLI::App& app, const CLI::ParseError& e) {
  const CLI::App* cmd = active_command(app);
  for (const CLI::Option* o : cmd->get_options())
    if (o->get_required() && o->count() == 0)
      return InputError(option_where(o->get_name()), "", "missing required option",
                        o->get_name() + " " + o->get_type_name() + " (" + see_help(cmd) + ")");
  return InputError({"command line", 0, ""}, "", e.what(), see_help(cmd));
}

// An option without its value or given twice; CLI11's text starts with the option's name.
InputError argument_count_error(const CLI::App& app, const CLI::ParseError& e) {
  const CLI::App* cmd = active_command(app);
  const std::string what = e.what();
  for (const CLI::Option* o : cmd->get_options()) {
    if (what.rfind(o->get_name() + ":", 0) != 0) continue;
    if (o->count() > 1)
      return InputError(option_where(o->get_name()), "", "given more than once", "the option once (" + see_help(cmd) + ")");
    return InputError(option_where(o->get_name()), "", "the option needs a value",
                      o->get_name() + " " + o->get_type_name() + " (" + see_help(cmd) + ")");
  }
  return InputError({"command line", 0, ""}, "", what, see_help(cmd));
}

}  // namespace

InputError::Where option_where(const std::string& name) { return {"command line", 0, name}; }

std::string suggest(const std::string& word, const std::vector<std::string>& names) {
  return word.size() <= 4 * kMaxEchoedBytes ? did_you_mean(word, names) : std::string();
}

CLI::Option* add_parsed_option(CLI::App* sub, const std::string& name, std::function<void(const std::string&)> parse,
                               const std::string& doc, const std::string& type_name, const std::string& default_text) {
  // A raw callback: CLI11 hands over the text and converts nothing; a repeated option is a CLI11 error.
  CLI::callback_t callback = [parse = std::move(parse)](const CLI::results_t& results) {
    parse(results.empty() ? std::string() : results.back());
    return true;
  };
  auto* opt = sub->add_option(name, callback, doc);
  opt->type_name(type_name);
  if (!default_text.empty()) opt->default_str(default_text);
  return opt;
}

CLI::Option* add_seed_option(CLI::App* sub, const std::string& name, std::uint64_t& field, const std::string& doc) {
  auto parse = [&field, name](const std::string& text) { field = parse_unsigned(text, option_where(name), 0); };
  return add_parsed_option(sub, name, parse, doc + "; an unsigned 64-bit integer", "UINT64", std::to_string(field));
}

CLI::Option* add_real_option(CLI::App* sub, const std::string& name, double& field, double lo, double hi, const std::string& doc) {
  auto parse = [&field, name, lo, hi](const std::string& text) { field = parse_real(text, option_where(name), lo, hi); };
  const std::string range = range_text(lo, hi);
  return add_parsed_option(sub, name, parse, doc + "; a finite number" + (range == "(any)" ? "" : " " + range), "NUMBER",
                           std::isfinite(field) ? format_number(field) : std::string());
}

CLI::Option* add_positive_real_option(CLI::App* sub, const std::string& name, double& field, const std::string& doc) {
  auto parse = [&field, name](const std::string& text) {
    const double v = parse_real(text, option_where(name), -std::numeric_limits<double>::max(), std::numeric_limits<double>::max());
    if (v <= 0) throw InputError(option_where(name), text, "out of range", "a finite number > 0");
    field = v;
  };
  return add_parsed_option(sub, name, parse, doc + "; a finite number > 0", "NUMBER", "");
}

CLI::Option* add_real_list_option(CLI::App* sub, const std::string& name, std::vector<double>& field, const std::string& doc) {
  CLI::callback_t callback = [&field, name](const CLI::results_t& results) {
    field.clear();
    for (const auto& text : results) field.push_back(parse_finite_double(text, option_where(name)));
    return true;
  };
  auto* opt = sub->add_option(name, callback, doc);
  opt->type_name("NUMBER,...")->expected(1, CLI::detail::expected_max_vector_size)->delimiter(',');
  opt->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  return opt;
}

CLI::Option* add_output_option(CLI::App* sub, const std::string& name, std::string& field, const std::string& doc) {
  auto parse = [&field, name](const std::string& path) {
    check_output_path(path, option_where(name));  // refused before any work is done
    field = path;
  };
  return add_parsed_option(sub, name, parse, doc, "FILE", "");
}

void add_format_option(CLI::App* sub, Format& format, bool allow_yaml) {
  std::vector<std::string> names{"table", "json"};
  if (allow_yaml) names.push_back("yaml");
  auto parse = [&format, names](const std::string& text) {
    const std::string wanted = to_lower(trim(text));
    for (const auto& f : kFormats)
      if (wanted == f.name && std::find(names.begin(), names.end(), wanted) != names.end()) {
        format = f.format;
        return;
      }
    throw InputError(option_where("--format"), text, "unknown output format", join(names, ", ") + suggest(wanted, names));
  };
  add_parsed_option(sub, "--format", parse,
                    allow_yaml ? "output format: table (people), json (contract), yaml"
                               : "output format: table (people) or json (contract)",
                    join(names, "|"), "table");
}

InputError parse_error_as_input_error(const CLI::App& app, const CLI::ParseError& e) {
  if (dynamic_cast<const CLI::ExtrasError*>(&e)) return extra_argument_error(app);
  if (dynamic_cast<const CLI::RequiredError*>(&e)) return required_error(app, e);
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&e)) return argument_count_error(app, e);
  return InputError({"command line", 0, ""}, "", e.what(), see_help(active_command(app)));
}

std::string write_standard_output(const std::string& text) {
  errno = 0;
  const std::size_t written = std::fwrite(text.data(), 1, text.size(), stdout);
  int err = errno;
  if (std::fflush(stdout) != 0 && err == 0) err = errno;
  if (written == text.size() && !std::ferror(stdout)) return "";
  return std::strerror(err != 0 ? err : EIO);
}

std::vector<double> parse_numbers_option(const std::string& text, const std::string& option, std::size_t count) {
  const auto v = parse_double_list(text, option_where(option));
  if (count != 0 && v.size() != count)
    throw InputError(option_where(option), text, "wrong number of values (" + std::to_string(v.size()) + ")",
                     "exactly " + std::to_string(count) + " comma-separated numbers");
  return v;
}


}  // namespace pickopt::cli
