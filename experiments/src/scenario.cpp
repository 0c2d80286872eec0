// Scenario parameters declared once per task (task.hpp): parsing with ranges, sources, defaults, canonical JSON.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <fmt/format.h>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/text_io.hpp"
#include "pickopt/experiments/task.hpp"

namespace pickopt::experiments {
namespace {

using nlohmann::json;

std::string join(const std::vector<std::string>& items, const std::string& sep = ", ") {
  std::string s;
  for (const auto& i : items) s += (s.empty() ? "" : sep) + i;
  return s;
}

/// `${NAME}` and `${NAME:-default}` in a file path, from the environment. PICKOPT_DATA, when unset, is
/// ../shared/data (the workplace's reference data beside the project). Unset without a default: InputError.
std::string expand_variables(const std::string& text, const InputError::Where& where) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    if (text.compare(i, 2, "${") != 0) {
      out += text[i++];
      continue;
    }
    const auto close = text.find('}', i);
    if (close == std::string::npos) throw InputError(where, text, "unclosed ${", "${NAME} or ${NAME:-default}");
    std::string name = text.substr(i + 2, close - i - 2), fallback;
    bool has_fallback = false;
    if (const auto dash = name.find(":-"); dash != std::string::npos) {
      fallback = name.substr(dash + 2);
      name.resize(dash);
      has_fallback = true;
    }
    if (name.empty() || name.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
      throw InputError(where, text, "bad variable name '" + name + "'", "${NAME} with letters, digits and _");
    const char* value = std::getenv(name.c_str());
    if (value) out += value;
    else if (has_fallback) out += fallback;
    else if (name == "PICKOPT_DATA") out += "../shared/data";
    else throw InputError(where, text, "the environment variable " + name + " is not set", "set it, or write ${" + name + ":-default}");
    i = close + 1;
  }
  return out;
}

std::string resolve_path(const std::string& base, const std::string& p) {
  const std::filesystem::path path(p);
  return path.is_absolute() ? p : (std::filesystem::path(base) / path).lexically_normal().string();
}

std::string value_text(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  return format_number(v.get<double>());
}

}  // namespace

std::string ScenarioParam::allowed() const {
  switch (type) {
    case Type::Integer:  // seeds reach 1.8e19: beyond long long, printed unsigned (a cast would overflow)
      if (hi > 9.2e18 && lo >= 0) return fmt::format("[{}, {}]", static_cast<unsigned long long>(lo), static_cast<unsigned long long>(hi));
      return range_text(static_cast<long long>(lo), static_cast<long long>(hi));
    case Type::Real:
      if (lo_open && std::isinf(hi)) return fmt::format("> {}", format_number(lo));
      if (lo_open) return fmt::format("({}, {}]", format_number(lo), format_number(hi));  // not "(" + s: GCC 12 -Wrestrict false positive
      return range_text(lo, hi);
    case Type::Bool: return "true|false";
    case Type::Choice: return join(choices, "|");
    case Type::File: return "a file path (relative to the descriptor; ${NAME} from the environment)";
    case Type::Text: return "a text";
  }
  return "";
}

const json& Scenario::value(const std::string& key) const { return values.at(key); }

InputError::Where Scenario::where_of(const std::string& key) const {
  if (const auto it = where.find(key); it != where.end()) return it->second;
  InputError::Where w = at;
  w.key = "problem." + key;
  return w;
}

ScenarioSchema::ScenarioSchema(std::vector<ScenarioParam> params, std::vector<std::string> sources,
                               std::map<std::string, std::string> source_docs)
    : params_(std::move(params)), sources_(std::move(sources)), source_docs_(std::move(source_docs)) {}

const ScenarioParam* ScenarioSchema::find(const std::string& key) const {
  for (const auto& p : params_)
    if (p.key == key) return &p;
  return nullptr;
}

std::vector<std::string> ScenarioSchema::keys() const {
  std::vector<std::string> out;
  for (const auto& p : params_) out.push_back("problem." + p.key);
  return out;
}

std::string ScenarioSchema::group_of(const std::string& key) const {
  for (const auto& g : sources_)
    if (key == g || key.rfind(g + ".", 0) == 0) return g;
  return "";
}

bool ScenarioSchema::applies(const Scenario& s, const ScenarioParam& p) const {
  const std::string g = group_of(p.key);
  if (!g.empty() && g != s.source) return false;
  if (!p.only_sources.empty() && std::find(p.only_sources.begin(), p.only_sources.end(), s.source) == p.only_sources.end()) return false;
  return !failed_condition(s, p).has_value();
}

std::optional<ScenarioParam::Condition> ScenarioSchema::failed_condition(const Scenario& s, const ScenarioParam& p) const {
  auto holds = [&](const std::string& key, const std::vector<std::string>& values) {
    const auto it = s.values.find(key);
    std::string v;
    if (it != s.values.end()) v = value_text(it->second);
    else if (const ScenarioParam* w = find(key)) v = w->default_value;
    return std::find(values.begin(), values.end(), v) != values.end();
  };
  if (!p.when_key.empty() && !holds(p.when_key, p.when_values)) return ScenarioParam::Condition{p.when_key, p.when_values};
  for (const auto& c : p.also_when)
    if (!holds(c.key, c.values)) return c;
  return std::nullopt;
}

void ScenarioSchema::set(Scenario& s, const std::string& key, const std::string& text, const InputError::Where& where) const {
  const ScenarioParam* p = find(key);
  if (!p) throw InputError(where, "problem." + key, "unknown scenario parameter" + did_you_mean("problem." + key, keys()), join(keys()));
  const std::string g = group_of(key);
  if (!g.empty() && !s.source.empty() && g != s.source) {
    const auto doc = source_docs_.find(g);
    throw InputError(where, text, "the problem is not " + (doc == source_docs_.end() ? g : doc->second),
                     "keys of the problem's own source (" + s.source + "); change the problem to sweep " + g);
  }
  json v;
  switch (p->type) {
    case ScenarioParam::Type::Integer: {
      if (p->lo >= 0) v = parse_unsigned(text, where, static_cast<std::uint64_t>(p->lo),
                                         std::isinf(p->hi) ? std::numeric_limits<std::uint64_t>::max() : static_cast<std::uint64_t>(p->hi));
      else v = parse_integer(text, where, static_cast<long long>(p->lo), static_cast<long long>(p->hi));
      break;
    }
    case ScenarioParam::Type::Real: {
      double x = 0;
      try {
        x = parse_real(text, where, -std::numeric_limits<double>::max(), std::numeric_limits<double>::max());
      } catch (const InputError&) {
        throw InputError(where, text, "not a finite number", p->allowed());
      }
      if (x < p->lo || x > p->hi || (p->lo_open && x == p->lo)) throw InputError(where, text, "out of range", p->allowed());
      v = x;
      break;
    }
    case ScenarioParam::Type::Bool: v = parse_bool(text, where); break;
    case ScenarioParam::Type::Choice:
      if (std::find(p->choices.begin(), p->choices.end(), text) == p->choices.end())
        throw InputError(where, text, "unknown " + key.substr(key.rfind('.') + 1) + did_you_mean(text, p->choices), p->allowed());
      v = text;
      break;
    case ScenarioParam::Type::File:
      if (text.empty()) throw InputError(where, text, "empty file path", p->allowed());
      // a path that starts with a variable is taken as the variable says (like a shell); others are relative
      // to the descriptor's folder
      v = text.rfind("${", 0) == 0 ? expand_variables(text, where) : resolve_path(s.base_dir, expand_variables(text, where));
      break;
    case ScenarioParam::Type::Text: v = text; break;
  }
  s.values[key] = std::move(v);
  s.where[key] = where;
}

void ScenarioSchema::resolve(Scenario& s) const {
  for (auto it = s.values.begin(); it != s.values.end();)  // defaults of an earlier resolve are chosen afresh
    it = s.where.count(it->first) ? std::next(it) : s.values.erase(it);
  if (!sources_.empty()) {
    std::vector<std::string> given;
    for (const auto& [k, v] : s.values) {
      const std::string g = group_of(k);
      if (!g.empty() && std::find(given.begin(), given.end(), g) == given.end()) given.push_back(g);
    }
    std::vector<std::string> docs;
    for (const auto& g : sources_) docs.push_back(g + (source_docs_.count(g) ? " (" + source_docs_.at(g) + ")" : ""));
    if (given.size() != 1) {
      InputError::Where w = s.at;
      if (given.size() > 1)  // at the first key of the second source given
        for (const auto& [k, v] : s.values)
          if (group_of(k) == given[1]) {
            w = s.where_of(k);
            break;
          }
      throw InputError(w, given.empty() ? "none given" : join(given, " and "), "exactly one problem source is needed", join(docs, ", "));
    }
    s.source = given.front();
  }
  for (const auto& p : params_) {
    const bool on = applies(s, p);
    if (!on && s.has(p.key)) {
      const std::string g = group_of(p.key);
      std::string why, fix;
      if (!g.empty() && g != s.source) {
        why = "this parameter belongs to the source '" + g + "', the problem's is '" + s.source + "'";
        fix = "remove it, or make the problem's source " + g;
      } else if (!p.only_sources.empty() && std::find(p.only_sources.begin(), p.only_sources.end(), s.source) == p.only_sources.end()) {
        why = "this parameter does not apply to the source '" + s.source + "'";
        fix = "remove it (it applies to " + join(p.only_sources, ", ") + ")";
      } else {
        const auto c = failed_condition(s, p);
        const std::string key = c ? c->key : p.when_key;
        why = "this parameter applies only when problem." + key + " is " + join(c ? c->values : p.when_values, " or ");
        fix = "remove it, or set problem." + key;
      }
      throw InputError(s.where_of(p.key), value_text(s.value(p.key)), why, fix);
    }
    if (!on || s.has(p.key)) continue;
    if (p.required) {
      InputError::Where w = s.at;
      w.key = "problem." + p.key;
      throw InputError(w, "", "missing key", p.doc + ": " + p.allowed());
    }
    if (!p.default_value.empty()) {
      Scenario tmp = s;  // parse the default through the same path (a bad default is a bug: logic_error)
      try {
        set(tmp, p.key, p.default_value, {"default", 0, p.key});
      } catch (const InputError& e) {
        throw std::logic_error(std::string("bad scenario default: ") + e.what());
      }
      s.values[p.key] = tmp.values[p.key];
    }
  }
}

json ScenarioSchema::to_json(const Scenario& s) const {
  json out = json::object();
  for (const auto& p : params_) {
    if (!applies(s, p) || !s.has(p.key)) continue;
    json* at = &out;
    std::string rest = p.key;
    for (auto dot = rest.find('.'); dot != std::string::npos; dot = rest.find('.')) {
      at = &(*at)[rest.substr(0, dot)];
      rest = rest.substr(dot + 1);
    }
    (*at)[rest] = s.value(p.key);
  }
  return out;
}

void check_settings_at(const std::function<void(const Settings&)>& make, const Settings& settings, const InputError::Where& fallback) {
  try {
    make(settings);
  } catch (const InputError& err) {
    if (err.where().file != "option") throw;
    // A rule between options (e.g. Ts > Tf) names no line: point at the setting of that key, else at `fallback`.
    InputError::Where w = fallback;
    for (const auto& s : settings)
      if (s.key == err.where().key) w = s.where;
    std::string problem = err.what();
    const std::string prefix = "option: key '" + err.where().key + "': ";
    if (problem.rfind(prefix, 0) == 0) problem = problem.substr(prefix.size());
    for (const char* cut : {" (got '", "; allowed: "})
      if (const auto at = problem.find(cut); at != std::string::npos) problem.resize(at);
    throw InputError(w, err.value(), problem, err.allowed());
  }
}

}  // namespace pickopt::experiments
