#include "pickopt/experiments/descriptor.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <map>
#include <set>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/sequencing.hpp"
#include "pickopt/core/text_io.hpp"
#include "pickopt/core/yaml_input.hpp"

namespace pickopt::embedded {
const std::map<std::string, std::string>& descriptor_files();  // generated from experiments/descriptors/*.yaml
}

namespace pickopt::experiments {
namespace {

std::string resolve(const std::string& base, const std::string& p) {
  const std::filesystem::path path(p);
  return path.is_absolute() ? p : (std::filesystem::path(base) / path).lexically_normal().string();
}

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

}  // namespace

void check_solver_settings(const std::string& solver, const Settings& settings, const InputError::Where& fallback) {
  try {
    solvers::SolverRegistry::builtin().create(solver, settings);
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

const std::vector<std::string>& scenario_keys() {
  static const std::vector<std::string> keys{"problem.generate.fruits", "problem.generate.radius_m", "problem.generate.height_m",
                                             "problem.generate.seed", "problem.metric", "problem.start", "problem.end",
                                             "problem.instance", "problem.fruits"};
  return keys;
}

void set_scenario_value(ProblemSpec& spec, const std::string& key, const std::string& value, const InputError::Where& where,
                        const std::string& base_dir) {
  const bool generated = spec.generate_n > 0;
  auto need_generated = [&] {
    if (!generated) throw InputError(where, value, "the problem is not generated", "problem.generate: {fruits: N, ...} to sweep generator parameters");
  };
  if (key == "problem.generate.fruits") {
    spec.generate_n = parse_unsigned(value, where, 1, max_problem_nodes());
    spec.where.source = where;
  } else if (key == "problem.generate.radius_m") {
    need_generated();
    const double r = parse_real(value, where, -std::numeric_limits<double>::max(), std::numeric_limits<double>::max());
    if (!(r > 0)) throw InputError(where, value, "must be positive", "> 0 m");
    spec.radius_m = r;
  } else if (key == "problem.generate.height_m") {
    need_generated();
    spec.height_m = parse_real(value, where, -std::numeric_limits<double>::max(), std::numeric_limits<double>::max());
  } else if (key == "problem.generate.seed") {
    need_generated();
    spec.scene_seed = parse_unsigned(value, where, 0);
  } else if (key == "problem.metric") {
    if (value != "2d" && value != "3d") throw InputError(where, value, "unknown metric", "2d, 3d");
    spec.metric = value;
    spec.where.metric = where;
  } else if (key == "problem.start") {
    spec.start = value;
    spec.where.start = where;
  } else if (key == "problem.end") {
    spec.end = value;
    spec.where.end = where;
  } else if (key == "problem.instance") {
    if (spec.instance.empty()) throw InputError(where, value, "the problem is not a TSPLIB instance", "problem.instance: FILE to sweep instances");
    spec.instance = resolve(base_dir, value);
    spec.where.source = where;
  } else if (key == "problem.fruits") {
    if (spec.fruits.empty()) throw InputError(where, value, "the problem is not a fruit file", "problem.fruits: FILE to sweep fruit files");
    spec.fruits = resolve(base_dir, value);
    spec.where.source = where;
  } else {
    throw InputError(where, key, "unknown scenario parameter" + did_you_mean(key, scenario_keys()), join(scenario_keys()));
  }
}

ExperimentDescriptor parse_descriptor(const std::string& yaml_text, const std::string& source, const std::string& base_dir) {
  YamlReader c{source};
  const YAML::Node root = load_yaml(yaml_text, source);
  c.only(root, {"name", "description", "problem", "seed", "reference", "entries", "budget", "sweep"}, "");
  ExperimentDescriptor d;
  d.source = source;
  d.base_dir = base_dir;
  if (!root["name"]) throw InputError({source, 1, "name"}, "", "missing key", "the experiment's name");
  d.name = c.text(root["name"], "name");
  if (root["description"]) d.description = c.text(root["description"], "description");
  const YAML::Node prob = root["problem"];
  if (!prob) throw InputError({source, 1, "problem"}, "", "missing key", "instance, fruits or generate");
  c.only(prob, {"instance", "fruits", "generate", "metric", "start", "end"}, "problem");
  if (prob["instance"]) d.problem.instance = resolve(base_dir, c.text(prob["instance"], "problem.instance"));
  if (prob["fruits"]) d.problem.fruits = resolve(base_dir, c.text(prob["fruits"], "problem.fruits"));
  d.problem.where.source = c.at(prob, "problem");
  d.problem.where.source.key = "problem.instance/fruits/generate";
  if (const YAML::Node g = prob["generate"]) {
    c.only(g, {"fruits", "radius_m", "height_m", "seed"}, "problem.generate");
    if (!g["fruits"]) throw InputError(c.at(g, "problem.generate.fruits"), "", "missing key", "number of fruits >= 1");
    d.problem.generate_n = c.count(g["fruits"], "problem.generate.fruits", 1, max_problem_nodes());
    for (const char* k : {"radius_m", "height_m", "seed"})
      if (g[k]) {
        const std::string key = std::string("problem.generate.") + k;
        set_scenario_value(d.problem, key, c.text(g[k], key), c.at(g[k], key), base_dir);
      }
  }
  for (const char* k : {"metric", "start", "end"})
    if (prob[k]) {
      const std::string key = std::string("problem.") + k;
      const std::string v = c.text(prob[k], key);
      if (std::string(k) == "metric") {  // the file check comes first (check_problem_spec), with this line
        d.problem.metric = v;
        d.problem.where.metric = c.at(prob[k], key);
      } else {
        set_scenario_value(d.problem, key, v, c.at(prob[k], key), base_dir);
      }
    }
  check_problem_spec(d.problem);  // sources, metric and end rule now, with the descriptor's lines
  const std::uint64_t seed = root["seed"] ? c.count(root["seed"], "seed", 0) : 1;
  solvers::Budget budget;
  if (const YAML::Node b = root["budget"]) {
    c.only(b, {"max_evaluations", "max_time_s"}, "budget");
    if (b["max_evaluations"]) budget.max_evaluations = c.count(b["max_evaluations"], "budget.max_evaluations", 0);
    if (b["max_time_s"]) budget.max_time_s = c.real(b["max_time_s"], "budget.max_time_s", 0.0);
  }
  const YAML::Node entries = root["entries"];
  if (!entries || !entries.IsSequence() || entries.size() == 0)
    throw InputError(entries ? c.at(entries, "entries") : InputError::Where{source, 1, "entries"}, "", "expected a non-empty list of solver entries",
                     "- {label: ..., solver: ..., runs: N, set: {key: value}, sweep: {grid: {key: [values]}}}");
  const auto& registry = solvers::SolverRegistry::builtin();
  // The top-level sweep: scenario keys, or options every entry's solver has (checked per entry below).
  SweepParts top;
  const YAML::Node top_sweep = root["sweep"];
  if (top_sweep)
    top = parse_sweep(c, top_sweep, "sweep", false, [&](const std::string& key, const InputError::Where& w) {
      // scenario keys are checked here; option keys against each entry's solver below
      if (key.rfind("problem.", 0) == 0 && std::find(scenario_keys().begin(), scenario_keys().end(), key) == scenario_keys().end())
        throw InputError(w, key, "unknown scenario parameter" + did_you_mean(key, scenario_keys()), join(scenario_keys()));
    });
  std::set<std::string> labels;
  std::size_t total_runs = 0;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const YAML::Node e = entries[i];
    const std::string path = "entries[" + std::to_string(i) + "]";
    c.only(e, {"label", "solver", "runs", "set", "bound", "sweep"}, path);
    ExperimentEntry entry;
    entry.where = c.at(e, path);
    if (!e["solver"]) throw InputError(c.at(e, path + ".solver"), "", "missing key", registry.names());
    entry.run.solver = c.text(e["solver"], path + ".solver");
    std::vector<std::string> solver_names;
    for (const auto& s : registry.list()) solver_names.push_back(s.name);
    if (std::find(solver_names.begin(), solver_names.end(), entry.run.solver) == solver_names.end())
      throw InputError(c.at(e["solver"], path + ".solver"), entry.run.solver, "unknown solver" + did_you_mean(entry.run.solver, solver_names),
                       registry.names());
    const auto& info = registry.info(entry.run.solver);
    entry.label = e["label"] ? c.text(e["label"], path + ".label") : entry.run.solver;
    if (!labels.insert(entry.label).second)
      throw InputError(e["label"] ? c.at(e["label"], path + ".label") : c.at(e, path + ".label"), entry.label,
                       "two entries have this label", "a label per entry (it names the entry's rows)");
    entry.run.runs = e["runs"] ? c.count(e["runs"], path + ".runs", 1, kMaxRuns) : 1;
    entry.run.seed = seed;
    entry.run.budget = budget;
    if (e["bound"]) entry.run.bound = c.boolean(e["bound"], path + ".bound");
    if (const YAML::Node set = e["set"]) {
      if (!set.IsMap()) throw InputError(c.at(set, path + ".set"), "", "expected a mapping of solver options", "{key: value}");
      for (const auto& kv : set) {
        const std::string k = kv.first.Scalar();
        entry.run.settings.push_back({k, c.text(kv.second, path + ".set." + k), {source, kv.first.Mark().line + 1, path + ".set." + k}});
      }
    }
    check_solver_settings(entry.run.solver, entry.run.settings, entry.where);  // options now, with their file and line
    std::vector<std::string> option_names;
    for (const auto& o : info.options) option_names.push_back(o.name);
    auto check_key = [&](const std::string& key, const InputError::Where& w) {
      if (key.rfind("problem.", 0) == 0) {
        if (std::find(scenario_keys().begin(), scenario_keys().end(), key) == scenario_keys().end())
          throw InputError(w, key, "unknown scenario parameter" + did_you_mean(key, scenario_keys()), join(scenario_keys()));
        return;
      }
      if (std::find(option_names.begin(), option_names.end(), key) != option_names.end()) return;
      std::vector<std::string> all = option_names;
      all.insert(all.end(), scenario_keys().begin(), scenario_keys().end());
      throw InputError(w, key, "not an option of solver '" + entry.run.solver + "' nor a scenario parameter" + did_you_mean(key, all),
                       (option_names.empty() ? std::string("(the solver takes no options)") : join(option_names)) + "; or problem.*");
    };
    // The top-level sweep's option keys must be options of this entry's solver too.
    for (const auto& p : top.points)
      for (const auto& v : p) check_key(v.key, v.where);
    SweepParts own;
    if (const YAML::Node s = e["sweep"]) {
      own = parse_sweep(c, s, path + ".sweep", true, check_key);
      if (own.repetitions > 0) {
        if (e["runs"])
          throw InputError(own.repetitions_where, std::to_string(own.repetitions), "repetitions given twice (also " + path + ".runs)",
                           "either runs or sweep.repetitions");
        entry.run.runs = own.repetitions;
      }
    }
    if (own.points.size() > kMaxPlanRuns / top.points.size() ||
        top.points.size() * own.points.size() > kMaxPlanRuns / entry.run.runs)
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
  }
  if (root["reference"]) {
    d.reference = c.text(root["reference"], "reference");
    if (!labels.count(d.reference)) {
      std::vector<std::string> ls;
      for (const auto& e : d.entries) ls.push_back(e.label);
      throw InputError(c.at(root["reference"], "reference"), d.reference, "no entry has this label" + did_you_mean(d.reference, ls), join(ls));
    }
  }
  return d;
}

std::vector<std::string> shipped_descriptors() {
  std::vector<std::string> names;
  for (const auto& [name, text] : embedded::descriptor_files()) names.push_back(name);
  return names;
}

ExperimentDescriptor load_descriptor(const std::string& path) {
  const auto& shipped = embedded::descriptor_files();
  std::string name = path.rfind("embedded:", 0) == 0 ? path.substr(9) : std::string();
  if (name.size() > 5 && name.substr(name.size() - 5) == ".yaml") name.resize(name.size() - 5);
  if (name.empty() && !std::filesystem::exists(path) && shipped.count(path)) name = path;
  if (!name.empty()) {
    const auto it = shipped.find(name);
    if (it == shipped.end())
      throw InputError({"command line", 0, "descriptor"}, path, "no shipped descriptor of this name" + did_you_mean(name, shipped_descriptors()),
                       join(shipped_descriptors()));
    return parse_descriptor(it->second, "embedded:" + name + ".yaml");
  }
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return parse_descriptor(read_text_file(path, "experiment descriptor", "a readable YAML file", ""), path, dir.empty() ? "." : dir);
}

ExperimentDescriptor default_descriptor() {
  return parse_descriptor(embedded::descriptor_files().at("default"), "embedded:default.yaml");
}

}  // namespace pickopt::experiments
