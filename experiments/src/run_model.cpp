#include "pickopt/experiments/run_model.hpp"

#include <yaml-cpp/yaml.h>

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <functional>
#include <limits>
#include <set>
#include <sstream>
#include <unordered_map>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/yaml_input.hpp"
#include "pickopt/experiments/task.hpp"

namespace pickopt::experiments {
namespace {

using nlohmann::json;

std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

const OptionInfo& option_info(const MethodInfo& info, const std::string& key) {
  for (const auto& o : info.options)
    if (o.name == key) return o;
  throw InputError({"option", 0, key}, key, "unknown option of '" + info.name + "'");
}

// An option's value as typed JSON: reals as numbers (non-finite ones as "inf"/"-inf"), integers, booleans, choices.
json typed_option(const OptionInfo& o, const std::string& text, const InputError::Where& w) {
  if (o.type == "real") {
    const double v = parse_real(text, w, -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(), true);
    if (!std::isfinite(v)) return v > 0 ? "inf" : "-inf";
    return v;
  }
  if (o.type == "integer") return parse_integer(text, w, std::numeric_limits<long long>::min(), std::numeric_limits<long long>::max());
  if (o.type == "bool") return parse_bool(text, w);
  return text;
}

// The text run_solver gets for a typed option value (round-trips through the option's own parser).
std::string option_text(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  return format_number(v.get<double>());
}

json scenario_value(const json& scenario, const std::string& key) {  // "problem.generate.fruits" -> its value
  const json* at = &scenario;
  std::stringstream ss(key.substr(8));
  for (std::string part; std::getline(ss, part, '.');) {
    if (!at->is_object() || !at->contains(part)) return nullptr;
    at = &(*at)[part];
  }
  return *at;
}

void flatten(const json& j, const std::string& prefix, std::map<std::string, std::string>& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) flatten(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out);
    if (j.empty()) out[prefix] = "{}";
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) flatten(j[i], prefix + "[" + std::to_string(i) + "]", out);
    if (j.empty()) out[prefix] = "[]";
  } else {
    out[prefix] = dump(j);
  }
}

void emit_yaml(const json& j, int indent, std::string& out) {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  auto inline_value = [](const json& v) -> std::string {
    if (v.is_object() && v.empty()) return "{}";
    if (v.is_array() && v.empty()) return "[]";
    return dump(v);  // strings double-quoted (JSON escapes are YAML escapes), numbers, booleans, null
  };
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      const json& v = it.value();
      out += pad + dump(json(it.key())) + ":";
      if ((v.is_object() || v.is_array()) && !v.empty()) {
        out += "\n";
        emit_yaml(v, indent + 2, out);
      } else {
        out += " " + inline_value(v) + "\n";
      }
    }
  } else if (j.is_array()) {
    for (const auto& v : j) {
      if ((v.is_object() || v.is_array()) && !v.empty()) {
        out += pad + "-\n";
        emit_yaml(v, indent + 2, out);
      } else {
        out += pad + "- " + inline_value(v) + "\n";
      }
    }
  } else {
    out += pad + inline_value(j) + "\n";
  }
}

json node_to_json(const YAML::Node& n) {
  if (n.IsMap()) {
    json o = json::object();
    for (const auto& kv : n) o[kv.first.Scalar()] = node_to_json(kv.second);
    return o;
  }
  if (n.IsSequence()) {
    json a = json::array();
    for (const auto& v : n) a.push_back(node_to_json(v));
    return a;
  }
  if (!n.IsScalar()) return nullptr;
  if (n.Tag() == "!") return n.Scalar();  // quoted: a string
  const json parsed = json::parse(n.Scalar(), nullptr, false);
  return parsed.is_discarded() ? json(n.Scalar()) : parsed;
}

}  // namespace

std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char ch : bytes) {
    h ^= static_cast<unsigned char>(ch);
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string hex64(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, v);
  return buf;
}

RunPlan make_plan(const ExperimentDescriptor& d) {
  const Task& task = d.task_impl();
  const ScenarioSchema& schema = task.scenario();
  const std::string method_key = task.method_key();
  const auto methods = task.methods();
  RunPlan plan;
  plan.descriptor = d;
  json entries = json::array();
  std::unordered_map<std::uint64_t, int> line_of_id;  // a repeated sweep point gives a repeated run id: refused
  ErrorCollector errors;
  for (std::size_t ei = 0; ei < d.entries.size(); ++ei) {
    const ExperimentEntry& e = d.entries[ei];
    const auto mit = std::find_if(methods.begin(), methods.end(), [&](const MethodInfo& m) { return m.name == e.run.solver; });
    if (mit == methods.end()) throw std::logic_error("make_plan: entry method not of the task: " + e.run.solver);
    const MethodInfo& info = *mit;
    json base_options = json::object();
    for (const auto& o : info.options) base_options[o.name] = typed_option(o, o.default_value, {"option", 0, o.name});
    for (const auto& s : e.run.settings) base_options[s.key] = typed_option(option_info(info, s.key), s.value, s.where);
    json points = json::array();
    for (std::size_t pi = 0; pi < e.points.size(); ++pi) {
      const SweepPoint& point = e.points[pi];
      Scenario scenario = d.scenario;
      Settings settings = e.run.settings;
      const InputError::Where here = point.empty() ? e.where : point.front().where;
      const bool ok = errors.check([&] {
        bool scenario_changed = false;
        for (const auto& v : point) {
          if (v.key.rfind("problem.", 0) == 0) {
            schema.set(scenario, v.key.substr(8), v.value, v.where);
            scenario_changed = true;
          } else {
            std::erase_if(settings, [&](const Setting& s) { return s.key == v.key; });
            settings.push_back({v.key, v.value, v.where});
          }
        }
        if (scenario_changed) schema.resolve(scenario);
        task.check_method(e.run.solver, settings, here);
      });
      if (!ok) continue;
      json options = base_options;
      for (const auto& s : settings) options[s.key] = typed_option(option_info(info, s.key), s.value, s.where);
      Settings effective;
      for (auto it = options.begin(); it != options.end(); ++it) {
        InputError::Where w{"option", 0, it.key()};
        for (const auto& s : settings)
          if (s.key == it.key()) w = s.where;
        effective.push_back({it.key(), option_text(it.value()), w});
      }
      const json scenario_j = schema.to_json(scenario);
      json point_json = json::object();
      for (const auto& v : point)
        point_json[v.key] = v.key.rfind("problem.", 0) == 0 ? scenario_value(scenario_j, v.key) : options[v.key];
      points.push_back(point_json);
      for (std::size_t r = 0; r < e.run.runs; ++r) {
        PlannedRun run;
        run.index = plan.runs.size();
        run.entry = ei;
        run.point = pi;
        run.repetition = r;
        run.scenario = scenario;
        run.settings = effective;
        run.config = {{"task", d.task},
                      {"experiment", d.name},
                      {"entry", e.label},
                      {method_key, e.run.solver},
                      {"options", options},
                      {"problem", scenario_j},
                      {"repetition", r},
                      {"master_seed", e.run.seed}};
        if (d.task == "sequence" || d.task == "plan")  // the solver budget belongs to sequencing and plan runs
          run.config["budget"] = {{"max_evaluations", e.run.budget.max_evaluations}, {"max_time_s", e.run.budget.max_time_s}};
        if (d.task == "sequence") run.config["bound"] = e.run.bound;
        run.stream = fnv1a64(dump(run.config));
        run.id = hex64(run.stream);
        if (const auto it = line_of_id.find(run.stream); it != line_of_id.end()) {
          errors.check([&] {
            throw InputError(here, e.label, "this sweep point repeats a run already planned (line " + std::to_string(it->second) + ")",
                             "distinct sweep points (use repetitions for repeated runs)");
          });
          break;
        }
        line_of_id.emplace(run.stream, here.line);
        plan.runs.push_back(std::move(run));
      }
    }
    json entry_j = {{"label", e.label}, {method_key, e.run.solver}, {"repetitions", e.run.runs}, {"options", base_options}, {"points", points}};
    if (d.task == "sequence") entry_j["bound"] = e.run.bound;
    entries.push_back(entry_j);
  }
  errors.throw_if_any();
  plan.resolved = {{"experiment", d.name},
                   {"description", d.description},
                   {"task", d.task},
                   {"master_seed", d.entries.front().run.seed},
                   {"reference", d.reference},
                   {"problem", schema.to_json(d.scenario)},
                   {"outputs", {{"trace", d.trace}, {"route", d.route}}},
                   {"entries", entries},
                   {"runs", plan.runs.size()}};
  if (d.moves) plan.resolved["outputs"]["moves"] = true;  // only when asked: older run directories stay resumable
  if (d.task == "sequence" || d.task == "plan") {
    const auto& b = d.entries.front().run.budget;
    plan.resolved["budget"] = {{"max_evaluations", b.max_evaluations}, {"max_time_s", b.max_time_s}};
  }
  return plan;
}

json config_columns(const json& config) {
  json row = json::object();
  for (const char* k : {"task", "experiment", "entry", "solver", "method", "repetition"})
    if (config.contains(k)) row[k] = config.at(k);
  for (auto it = config.at("options").begin(); it != config.at("options").end(); ++it) row["options." + it.key()] = it.value();
  std::map<std::string, std::string> flat;
  std::function<void(const json&, const std::string&)> walk = [&](const json& j, const std::string& prefix) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (it.value().is_object()) walk(it.value(), prefix + it.key() + ".");
      else row[prefix + it.key()] = it.value();
    }
  };
  walk(config.at("problem"), "problem.");
  return row;
}

std::vector<std::string> json_differences(const json& before, const json& after, std::size_t limit) {
  std::map<std::string, std::string> a, b;
  flatten(before, "", a);
  flatten(after, "", b);
  std::set<std::string> keys;
  for (const auto& [k, v] : a) keys.insert(k);
  for (const auto& [k, v] : b) keys.insert(k);
  std::vector<std::string> out;
  for (const auto& k : keys) {
    const auto ia = a.find(k), ib = b.find(k);
    const std::string va = ia == a.end() ? "(absent)" : ia->second, vb = ib == b.end() ? "(absent)" : ib->second;
    if (va == vb) continue;
    if (out.size() == limit) {
      out.push_back("...");
      break;
    }
    out.push_back(k + ": " + va + " -> " + vb);
  }
  return out;
}

std::string json_to_yaml(const json& j, const std::string& header_comment) {
  std::string out;
  std::stringstream ss(header_comment);
  for (std::string line; std::getline(ss, line);) out += "# " + line + "\n";
  emit_yaml(j, 0, out);
  return out;
}

json yaml_to_json(const std::string& yaml_text, const std::string& source) { return node_to_json(load_yaml(yaml_text, source)); }

}  // namespace pickopt::experiments
