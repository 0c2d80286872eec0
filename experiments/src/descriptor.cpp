#include "pickopt/experiments/descriptor.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <set>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/text_io.hpp"
#include "pickopt/core/yaml_input.hpp"

namespace pickopt::embedded {
const std::map<std::string, std::string>& descriptor_files();  // generated from experiments/descriptors/*.yaml
}

namespace pickopt::experiments {
namespace {

std::string join(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& i : items) { if (!s.empty()) s += ", "; s += i; }
  return s;
}

struct SweepParts {
  std::vector<SweepPoint> points{SweepPoint{}};
  std::uint64_t repetitions = 0;  // 0 = not given
  InputError::Where repetitions_where;
};

// The points of one `sweep:` mapping: grid (Cartesian) x zip (paired) x list (explicit); keys checked by `check_key`.
SweepParts parse_sweep(const YamlReader& c, const YAML::Node& s, const std::string& path, bool allow_repetitions,
                       const std::function<void(const std::string&, const InputError::Where&)>& check_key) {
  SweepParts out;
  if (allow_repetitions) c.only(s, {"grid", "zip", "list", "repetitions"}, path);
  else c.only(s, {"grid", "zip", "list"}, path);
  std::set<std::string> seen;
  auto claim = [&](const std::string& key, const InputError::Where& w) {
    check_key(key, w);
    if (!seen.insert(key).second) throw InputError(w, key, "key swept twice", "each key in one of grid, zip or list");
  };
  auto cross = [&](const std::vector<SweepPoint>& part) {
    if (part.size() > kMaxPlanRuns / out.points.size())  // checked before the product is built
      throw InputError(c.at(s, path), std::to_string(out.points.size()) + " x " + std::to_string(part.size()) + " points", "sweep too large",
                       "at most " + std::to_string(kMaxPlanRuns) + " runs");
    std::vector<SweepPoint> next;
    for (const auto& a : out.points)
      for (const auto& b : part) {
        SweepPoint p = a;
        p.insert(p.end(), b.begin(), b.end());
        next.push_back(std::move(p));
      }
    out.points = std::move(next);
  };
  auto values_of = [&](const YAML::Node& list, const std::string& key) {
    if (!list.IsSequence() || list.size() == 0)
      throw InputError(c.at(list, key), list.IsScalar() ? list.Scalar() : "", "expected a non-empty list of values", "[v1, v2, ...]");
    std::vector<SweepValue> vals;
    for (std::size_t i = 0; i < list.size(); ++i)
      vals.push_back({"", c.text(list[i], key + "[" + std::to_string(i) + "]"), c.at(list[i], key + "[" + std::to_string(i) + "]")});
    return vals;
  };
  if (const YAML::Node g = s["grid"]) {
    if (!g.IsMap()) throw InputError(c.at(g, path + ".grid"), "", "expected a mapping of key: [values]", "{Ts: [100, 1000], M: [50, 150]}");
    for (const auto& kv : g) {
      const std::string key = kv.first.Scalar();
      const std::string where_key = path + ".grid." + key;
      claim(key, c.at(kv.first, where_key));
      std::vector<SweepPoint> part;
      for (auto v : values_of(kv.second, where_key)) {
        v.key = key;
        part.push_back({v});
      }
      cross(part);
    }
  }
  if (const YAML::Node z = s["zip"]) {
    if (!z.IsMap()) throw InputError(c.at(z, path + ".zip"), "", "expected a mapping of key: [values] of equal lengths", "{Ts: [100, 1000], M: [50, 150]}");
    std::vector<SweepPoint> part;
    std::string first;
    for (const auto& kv : z) {
      const std::string key = kv.first.Scalar();
      const std::string where_key = path + ".zip." + key;
      claim(key, c.at(kv.first, where_key));
      const auto vals = values_of(kv.second, where_key);
      if (part.empty()) {
        part.resize(vals.size());
        first = key;
      } else if (vals.size() != part.size()) {
        throw InputError(c.at(kv.first, where_key), std::to_string(vals.size()) + " values", "zip lists differ in length",
                         std::to_string(part.size()) + " values, as '" + first + "'");
      }
      for (std::size_t i = 0; i < vals.size(); ++i) {
        SweepValue v = vals[i];
        v.key = key;
        part[i].push_back(v);
      }
    }
    if (!part.empty()) cross(part);
  }
  if (const YAML::Node l = s["list"]) {
    if (!l.IsSequence() || l.size() == 0)
      throw InputError(c.at(l, path + ".list"), "", "expected a non-empty list of points", "[{Ts: 100, M: 50}, ...]");
    std::vector<SweepPoint> part;
    std::set<std::string> list_keys;
    for (std::size_t i = 0; i < l.size(); ++i) {
      const std::string pk = path + ".list[" + std::to_string(i) + "]";
      if (!l[i].IsMap()) throw InputError(c.at(l[i], pk), "", "expected a mapping of key: value", "{Ts: 100, M: 50}");
      SweepPoint p;
      for (const auto& kv : l[i]) {
        const std::string key = kv.first.Scalar();
        const auto w = c.at(kv.first, pk + "." + key);
        check_key(key, w);
        if (seen.count(key)) throw InputError(w, key, "key swept twice", "each key in one of grid, zip or list");
        list_keys.insert(key);
        p.push_back({key, c.text(kv.second, pk + "." + key), c.at(kv.second, pk + "." + key)});
      }
      part.push_back(std::move(p));
    }
    seen.insert(list_keys.begin(), list_keys.end());
    cross(part);
  }
  if (allow_repetitions && s["repetitions"]) {
    out.repetitions = c.count(s["repetitions"], path + ".repetitions", 1, kMaxRuns);
    out.repetitions_where = c.at(s["repetitions"], path + ".repetitions");
  }
  return out;
}

// Key paths "a.b[2].c" of an override, split into parts; [k] and .k both index sequences.
std::vector<std::string> path_parts(const std::string& path) {
  std::vector<std::string> parts;
  std::string cur;
  for (char ch : path) {
    if (ch == '.' || ch == '[' || ch == ']') {
      if (!cur.empty()) parts.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  if (!cur.empty()) parts.push_back(cur);
  return parts;
}

// Apply `key=value` overrides to a loaded document (see parse_descriptor).
void apply_overrides(YAML::Node root, const std::vector<std::string>& overrides) {
  for (const auto& o : overrides) {
    const InputError::Where where{"command line", 0, "override '" + o + "'"};
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError(where, o, "an override is key=value", "a descriptor key path and a YAML value, e.g. sweep.grid.alpha=[0.9,0.99] or entries.SA.set.M=100");
    const std::string path = o.substr(0, eq);
    YAML::Node value;
    try {
      value = load_yaml(o.substr(eq + 1), "override '" + o + "'");
    } catch (const InputError& e) {
      throw InputError(where, o.substr(eq + 1), "the value is not YAML", "a YAML scalar, [list] or {mapping}");
    }
    auto parts = path_parts(path);
    if (parts.size() >= 3 && parts[0] == "methods") {  // methods.LABEL.OPTION = entries.LABEL.set.OPTION
      parts[0] = "entries";
      parts.insert(parts.begin() + 2, "set");
    }
    if (parts.empty()) throw InputError(where, path, "empty key path", "e.g. seed, problem.generate.fruits, entries.SA.set.M");
    YAML::Node at = root;
    std::string walked;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      const std::string& k = parts[i];
      const bool last = i + 1 == parts.size();
      walked += (walked.empty() ? "" : ".") + k;
      if (at.IsSequence()) {
        std::size_t index = at.size();
        if (!k.empty() && std::all_of(k.begin(), k.end(), ::isdigit) && k.size() < 7) {
          index = std::stoul(k);
        } else {  // entries by label, or by solver/method name when they have no label
          for (std::size_t j = 0; j < at.size(); ++j) {
            const YAML::Node e = at[j];
            if (!e.IsMap()) continue;
            const bool labelled = e["label"] && e["label"].IsScalar();
            if ((labelled && e["label"].Scalar() == k) ||
                (!labelled && ((e["solver"] && e["solver"].IsScalar() && e["solver"].Scalar() == k) ||
                               (e["method"] && e["method"].IsScalar() && e["method"].Scalar() == k))))
              index = j;
          }
        }
        if (index >= at.size())
          throw InputError(where, walked, "no such list element", "an index below " + std::to_string(at.size()) + " or an entry's label");
        if (last) {
          at[index] = value;
          break;
        }
        YAML::Node next = at[index];
        at.reset(next);
        continue;
      }
      if (!at.IsMap() && !at.IsNull()) throw InputError(where, walked, "this part of the path is a single value, not a mapping", "a path through mappings and lists");
      if (last) {
        at[k] = value;
        break;
      }
      if (!at[k]) at[k] = YAML::Node(YAML::NodeType::Map);
      YAML::Node next = at[k];
      at.reset(next);
    }
  }
}

// Scenario values of a `problem:` mapping, nested mappings joined with '.', through the task's schema.
void read_scenario(const YamlReader& c, const YAML::Node& n, const std::string& prefix, const ScenarioSchema& schema, Scenario& s,
                   ErrorCollector& errors) {
  for (const auto& kv : n) {
    const std::string key = prefix.empty() ? kv.first.Scalar() : prefix + "." + kv.first.Scalar();
    const std::string where_key = "problem." + key;
    if (kv.second.IsMap() && !schema.find(key)) {
      read_scenario(c, kv.second, key, schema, s, errors);
      continue;
    }
    errors.check([&] { schema.set(s, key, c.text(kv.second, where_key), c.at(kv.second, where_key)); });
  }
}

}  // namespace

InputErrors::InputErrors(std::vector<InputError> errors)
    : InputError(errors.at(0).where(), errors.at(0).value(), "several problems", errors.at(0).allowed()), errors_(std::move(errors)) {
  text_ = std::to_string(errors_.size()) + " problems:";
  for (const auto& e : errors_) text_ += std::string("\n  ") + e.what();
}

void ErrorCollector::throw_if_any() const {
  if (errors_.empty()) return;
  std::vector<InputError> distinct;  // one line per problem: the same error met in several scenarios is said once
  std::set<std::string> seen;
  for (const auto& e : errors_)
    if (seen.insert(e.what()).second) distinct.push_back(e);
  if (distinct.size() == 1) throw distinct.front();
  throw InputErrors(distinct);
}

const Task& ExperimentDescriptor::task_impl() const {
  static std::map<std::string, std::shared_ptr<const Task>> cache;  // tasks are stateless: one instance per name
  static std::mutex m;
  std::lock_guard<std::mutex> lock(m);
  auto it = cache.find(task);
  if (it == cache.end()) it = cache.emplace(task, tasks().create(task, {}, {source, 0, "task"})).first;
  return *it->second;
}

ExperimentDescriptor parse_descriptor(const std::string& yaml_text, const std::string& source, const std::string& base_dir,
                                      const std::vector<std::string>& overrides) {
  YamlReader c{source};
  YAML::Node root = load_yaml(yaml_text, source);
  if (!root.IsMap()) throw InputError({source, 1, ""}, "", "a descriptor is a YAML mapping", "name:, problem:, entries:, ...");
  apply_overrides(root, overrides);
  ErrorCollector errors;
  errors.check([&] { c.only(root, {"name", "description", "task", "problem", "seed", "reference", "entries", "budget", "sweep", "outputs"}, ""); });
  ExperimentDescriptor d;
  d.source = source;
  d.base_dir = base_dir;
  errors.check([&] {
    if (!root["name"]) throw InputError({source, 1, "name"}, "", "missing key", "the experiment's name");
    d.name = c.text(root["name"], "name");
  });
  if (root["description"]) errors.check([&] { d.description = c.text(root["description"], "description"); });
  if (root["task"]) {
    const bool ok = errors.check([&] {
      d.task = c.text(root["task"], "task");
      tasks().info(d.task, c.at(root["task"], "task"));
    });
    if (!ok) errors.throw_if_any();  // nothing else can be checked against an unknown task
  }
  const Task& task = d.task_impl();
  const ScenarioSchema& schema = task.scenario();
  d.scenario.base_dir = base_dir;
  d.scenario.at = {source, 1, "problem"};
  const YAML::Node prob = root["problem"];
  bool scenario_ok = false;
  if (!prob) {
    scenario_ok = errors.check([&] { schema.resolve(d.scenario); });
  } else if (!prob.IsMap()) {
    errors.check([&] { throw InputError(c.at(prob, "problem"), "", "expected a mapping", "the scenario: " + join(schema.keys())); });
  } else {
    d.scenario.at = c.at(prob, "problem");
    ErrorCollector before;
    read_scenario(c, prob, "", schema, d.scenario, before);
    if (before.empty()) scenario_ok = errors.check([&] { schema.resolve(d.scenario); });
    else errors.check([&] { before.throw_if_any(); });
  }
  std::uint64_t seed = 1;
  if (root["seed"]) errors.check([&] { seed = c.count(root["seed"], "seed", 0); });
  solvers::Budget budget;
  if (const YAML::Node b = root["budget"]) {
    errors.check([&] {
      c.only(b, {"max_evaluations", "max_time_s"}, "budget");
      if (b["max_evaluations"]) budget.max_evaluations = c.count(b["max_evaluations"], "budget.max_evaluations", 0);
      if (b["max_time_s"]) budget.max_time_s = c.real(b["max_time_s"], "budget.max_time_s", 0.0);
    });
  }
  if (const YAML::Node o = root["outputs"]) {
    errors.check([&] {
      c.only(o, {"trace", "route", "moves"}, "outputs");
      if (o["trace"]) d.trace = c.boolean(o["trace"], "outputs.trace");
      if (o["route"]) d.route = c.boolean(o["route"], "outputs.route");
      if (o["moves"]) d.moves = c.boolean(o["moves"], "outputs.moves");
    });
  }
  const std::vector<std::string> scenario_keys = schema.keys();
  auto check_scenario_key = [&](const std::string& key, const InputError::Where& w) {
    if (std::find(scenario_keys.begin(), scenario_keys.end(), key) == scenario_keys.end())
      throw InputError(w, key, "unknown scenario parameter" + did_you_mean(key, scenario_keys), join(scenario_keys));
  };
  const YAML::Node entries = root["entries"];
  const std::string method_key = task.method_key();
  const auto methods = task.methods();
  std::vector<std::string> method_names;
  for (const auto& m : methods) method_names.push_back(m.name);
  if (!entries || !entries.IsSequence() || entries.size() == 0) {
    errors.check([&] {
      throw InputError(entries ? c.at(entries, "entries") : InputError::Where{source, 1, "entries"}, "", "expected a non-empty list of entries",
                       "- {label: ..., " + method_key + ": ..., runs: N, set: {key: value}, sweep: {grid: {key: [values]}}}");
    });
    errors.throw_if_any();
  }
  // The top-level sweep: scenario keys, or options every entry's method has (checked per entry below).
  SweepParts top;
  if (const YAML::Node top_sweep = root["sweep"])
    errors.check([&] {
      top = parse_sweep(c, top_sweep, "sweep", false, [&](const std::string& key, const InputError::Where& w) {
        if (key.rfind("problem.", 0) == 0) check_scenario_key(key, w);  // option keys against each entry's method below
      });
    });
  std::set<std::string> labels;
  std::size_t total_runs = 0;
  std::vector<std::string> allowed_entry_keys{"label", method_key, "runs", "set", "sweep"};
  for (const auto& k : task.entry_keys()) allowed_entry_keys.push_back(k);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    errors.check([&] {
      const YAML::Node e = entries[i];
      const std::string path = "entries[" + std::to_string(i) + "]";
      c.only(e, std::set<std::string>(allowed_entry_keys.begin(), allowed_entry_keys.end()), path);
      ExperimentEntry entry;
      entry.where = c.at(e, path);
      if (!e[method_key] && task.default_method().empty())
        throw InputError(c.at(e, path + "." + method_key), "", "missing key", join(method_names));
      entry.run.solver = e[method_key] ? c.text(e[method_key], path + "." + method_key) : task.default_method();
      if (std::find(method_names.begin(), method_names.end(), entry.run.solver) == method_names.end())
        throw InputError(c.at(e[method_key] ? e[method_key] : e, path + "." + method_key), entry.run.solver,
                         "unknown " + task.method_kind() + did_you_mean(entry.run.solver, method_names), join(method_names));
      const MethodInfo& info = *std::find_if(methods.begin(), methods.end(), [&](const MethodInfo& m) { return m.name == entry.run.solver; });
      entry.label = e["label"] ? c.text(e["label"], path + ".label") : entry.run.solver;
      if (!labels.insert(entry.label).second)
        throw InputError(e["label"] ? c.at(e["label"], path + ".label") : c.at(e, path + ".label"), entry.label,
                         "two entries have this label", "a label per entry (it names the entry's rows)");
      entry.run.runs = e["runs"] ? c.count(e["runs"], path + ".runs", 1, kMaxRuns) : 1;
      entry.run.seed = seed;
      entry.run.budget = budget;
      if (e["bound"]) entry.run.bound = c.boolean(e["bound"], path + ".bound");
      if (const YAML::Node set = e["set"]) {
        if (!set.IsMap()) throw InputError(c.at(set, path + ".set"), "", "expected a mapping of options", "{key: value}");
        for (const auto& kv : set) {
          const std::string k = kv.first.Scalar();
          entry.run.settings.push_back({k, c.text(kv.second, path + ".set." + k), c.at(kv.first, path + ".set." + k)});
        }
      }
      task.check_method(entry.run.solver, entry.run.settings, entry.where);  // options now, with their file and line
      std::vector<std::string> option_names;
      for (const auto& o : info.options) option_names.push_back(o.name);
      auto check_key = [&](const std::string& key, const InputError::Where& w) {
        if (key.rfind("problem.", 0) == 0) return check_scenario_key(key, w);
        if (std::find(option_names.begin(), option_names.end(), key) != option_names.end()) return;
        std::vector<std::string> all = option_names;
        all.insert(all.end(), scenario_keys.begin(), scenario_keys.end());
        throw InputError(w, key,
                         "not an option of " + task.method_kind() + " '" + entry.run.solver + "' nor a scenario parameter" + did_you_mean(key, all),
                         (option_names.empty() ? std::string("(it takes no options)") : join(option_names)) + "; or problem.*");
      };
      for (const auto& p : top.points)  // the top-level sweep's option keys must be options of this entry's method too
        for (const auto& v : p) check_key(v.key, v.where);
      SweepParts own;
      if (const YAML::Node sw = e["sweep"]) {
        own = parse_sweep(c, sw, path + ".sweep", true, check_key);
        if (own.repetitions > 0) {
          if (e["runs"])
            throw InputError(own.repetitions_where, std::to_string(own.repetitions), "repetitions given twice (also " + path + ".runs)",
                             "either runs or sweep.repetitions");
          entry.run.runs = own.repetitions;
        }
      }
      if (own.points.size() > kMaxPlanRuns / top.points.size() || top.points.size() * own.points.size() > kMaxPlanRuns / entry.run.runs)
        throw InputError(entry.where, std::to_string(top.points.size()) + " x " + std::to_string(own.points.size()) + " points x " +
                                          std::to_string(entry.run.runs) + " runs",
                         "plan too large", "at most " + std::to_string(kMaxPlanRuns) + " runs in all");
      for (const auto& a : top.points)
        for (const auto& b : own.points) {
          SweepPoint p = a;
          for (const auto& v : b) {
            const auto same = std::find_if(p.begin(), p.end(), [&](const SweepValue& x) { return x.key == v.key; });
            if (same != p.end())
              throw InputError(v.where, v.key, "key swept twice (also in the top-level sweep at line " + std::to_string(same->where.line) + ")",
                               "each key in one sweep");
            p.push_back(v);
          }
          entry.points.push_back(std::move(p));
        }
      total_runs += entry.points.size() * entry.run.runs;
      if (total_runs > kMaxPlanRuns)
        throw InputError(entry.where, std::to_string(total_runs) + " runs", "plan too large", "at most " + std::to_string(kMaxPlanRuns) + " runs in all");
      d.entries.push_back(std::move(entry));
    });
  }
  if (root["reference"]) {
    errors.check([&] {
      d.reference = c.text(root["reference"], "reference");
      if (!labels.count(d.reference)) {
        std::vector<std::string> ls(labels.begin(), labels.end());
        throw InputError(c.at(root["reference"], "reference"), d.reference, "no entry has this label" + did_you_mean(d.reference, ls), join(ls));
      }
    });
  }
  (void)scenario_ok;
  errors.throw_if_any();
  return d;
}

std::vector<std::string> shipped_descriptors() {
  std::vector<std::string> names;
  for (const auto& [name, text] : embedded::descriptor_files()) names.push_back(name);
  return names;
}

ExperimentDescriptor load_descriptor(const std::string& path, const std::vector<std::string>& overrides) {
  const auto& shipped = embedded::descriptor_files();
  std::string name = path.rfind("embedded:", 0) == 0 ? path.substr(9) : std::string();
  if (name.size() > 5 && name.substr(name.size() - 5) == ".yaml") name.resize(name.size() - 5);
  if (name.empty() && !std::filesystem::exists(path) && shipped.count(path)) name = path;
  if (!name.empty()) {
    const auto it = shipped.find(name);
    if (it == shipped.end())
      throw InputError({"command line", 0, "descriptor"}, path, "no shipped descriptor of this name" + did_you_mean(name, shipped_descriptors()),
                       join(shipped_descriptors()));
    return parse_descriptor(it->second, "embedded:" + name + ".yaml", ".", overrides);
  }
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return parse_descriptor(read_text_file(path, "experiment descriptor", "a readable YAML file", ""), path, dir.empty() ? "." : dir, overrides);
}

ExperimentDescriptor default_descriptor() {
  return parse_descriptor(embedded::descriptor_files().at("default"), "embedded:default.yaml");
}

}  // namespace pickopt::experiments
