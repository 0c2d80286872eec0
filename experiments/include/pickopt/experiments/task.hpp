#pragma once
// Experiment tasks: what one run of a descriptor does. A task names its methods (the solvers of `sequence`,
// the point-pair methods of `calibrate`, ...), declares its scenario parameters once (ScenarioSchema: type,
// range, default, doc, which source they belong to), builds each distinct scenario once (prepare) and turns one
// resolved run into one row of metrics (execute). Tasks are registered by name in the one registry template
// (core/registry.hpp): `sequence`, `calibrate`, `handeye`, `workspace`, `plan`, `moves` (tasks.cpp) and `allocate`
// (allocate_task.cpp).
#include <atomic>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/gap.hpp"
#include "pickopt/core/options.hpp"
#include "pickopt/core/registry.hpp"

namespace pickopt::experiments {

/// One scenario parameter, its key relative to `problem.` (e.g. "generate.fruits").
struct ScenarioParam {
  enum class Type { Integer, Real, Bool, Choice, File, Text };
  std::string key;
  Type type = Type::Real;
  std::string default_value;      ///< as text; empty: absent unless given
  double lo = -std::numeric_limits<double>::infinity();  ///< integers and reals: closed range
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;           ///< reals: lo excluded ("> 0")
  std::vector<std::string> choices;
  std::string doc;
  bool required = false;          ///< must be given when its source is chosen
  std::string when_key;           ///< applies only when the parameter when_key has one of when_values
  std::vector<std::string> when_values;
  /// Further conditions of the same kind, all of which must hold as well (e.g. a generator parameter that applies
  /// to one shape and to one move source: the moves task).
  struct Condition {
    std::string key;
    std::vector<std::string> values;
  };
  std::vector<Condition> also_when;
  std::vector<std::string> only_sources;  ///< applies only with one of these sources (empty: with any)
  std::string allowed() const;    ///< readable allowed values, e.g. "[1, 28104]", "> 0", "disc|rectangle"
};

/// A scenario as given: typed values of the task's parameters with where each was written. After
/// ScenarioSchema::resolve every applicable parameter has a value (its default when not given).
struct Scenario {
  std::string source;                              ///< the chosen source group ("" when the task has none)
  std::map<std::string, nlohmann::json> values;    ///< key -> typed value
  std::map<std::string, InputError::Where> where;  ///< key -> where it was given
  InputError::Where at;                            ///< the `problem:` mapping (for errors naming no key)
  std::string base_dir = ".";                      ///< relative files resolve against it

  bool has(const std::string& key) const { return values.count(key) > 0; }
  const nlohmann::json& value(const std::string& key) const;  ///< std::out_of_range when absent (a bug)
  double real(const std::string& key) const { return value(key).get<double>(); }
  std::uint64_t count(const std::string& key) const { return value(key).get<std::uint64_t>(); }
  std::string text(const std::string& key) const { return value(key).get<std::string>(); }
  bool flag(const std::string& key) const { return value(key).get<bool>(); }
  /// Where `key` was given; else the problem mapping with key "problem.<key>".
  InputError::Where where_of(const std::string& key) const;
};

class ScenarioSchema {
 public:
  /// `sources`: groups of which exactly one must be given (a key is in group G when it is G or starts "G.");
  /// `source_docs`: what each is, for messages ("a TSPLIB instance"). No sources: every parameter applies.
  ScenarioSchema(std::vector<ScenarioParam> params, std::vector<std::string> sources = {},
                 std::map<std::string, std::string> source_docs = {});

  /// Set one parameter from text (a descriptor value, a swept value, a command-line override). InputError at
  /// `where` for an unknown key (did-you-mean, with the "problem." prefix), a bad value (with the allowed range),
  /// or a key of another source than the one a resolved scenario has.
  void set(Scenario& s, const std::string& key, const std::string& text, const InputError::Where& where) const;
  /// Exactly one source, required parameters given, parameters that do not apply refused (at their line),
  /// defaults filled in for the rest.
  void resolve(Scenario& s) const;
  /// The canonical scenario: the applicable values nested by key path ({"generate": {"fruits": 20, ...}}).
  nlohmann::json to_json(const Scenario& s) const;
  /// Every key with the "problem." prefix, for sweeps and messages.
  std::vector<std::string> keys() const;
  const std::vector<ScenarioParam>& params() const { return params_; }
  const ScenarioParam* find(const std::string& key) const;

 private:
  std::string group_of(const std::string& key) const;
  bool applies(const Scenario& s, const ScenarioParam& p) const;
  /// The first condition of p (when_key, then also_when) that the scenario does not meet; nullopt when all hold.
  std::optional<ScenarioParam::Condition> failed_condition(const Scenario& s, const ScenarioParam& p) const;
  std::vector<ScenarioParam> params_;
  std::vector<std::string> sources_;
  std::map<std::string, std::string> source_docs_;
};

struct MethodInfo {
  std::string name;
  std::string summary;
  std::vector<OptionInfo> options;
};

/// A scenario built once for the runs that share it (a sequencing problem, a set of point pairs, a robot).
class Prepared {
 public:
  virtual ~Prepared() = default;
};

/// What one run gets.
struct RunRequest {
  const nlohmann::json& config;  ///< the resolved configuration (run_model.hpp)
  const Settings& settings;      ///< the method's effective options, with their descriptor locations
  std::uint64_t seed = 0;        ///< master seed
  std::uint64_t stream = 0;      ///< the run's stream: Rng::for_run(seed, stream)
  const std::atomic<bool>* cancel = nullptr;
  bool trace = false;            ///< descriptor outputs.trace: the convergence trace in the row
  bool route = false;            ///< descriptor outputs.route: the route (labels and coordinates) in the row
  bool moves = false;            ///< descriptor outputs.moves: the per-move values in the row (the moves task)
};

class Task {
 public:
  virtual ~Task() = default;
  virtual std::string name() const = 0;
  /// The entry key naming the method: "solver" (sequence) or "method".
  virtual std::string method_key() const = 0;
  /// For messages: "solver", "point-pair method", "hand-eye method", "workspace method".
  virtual std::string method_kind() const = 0;
  /// The method of an entry that names none ("" = the entry must name one): `auto` for sequence.
  virtual std::string default_method() const { return ""; }
  virtual std::vector<MethodInfo> methods() const = 0;
  /// Build the method from settings: unknown options and bad values at each setting's line; a rule between
  /// options that names no line is reported at the setting of its key, else at `fallback`.
  virtual void check_method(const std::string& method, const Settings& settings, const InputError::Where& fallback) const = 0;
  virtual const ScenarioSchema& scenario() const = 0;
  /// Entry keys beyond label, solver|method, runs, set, sweep (e.g. "bound" for sequence).
  virtual std::vector<std::string> entry_keys() const { return {}; }
  /// Build a resolved scenario (read files, generate). InputError at the scenario's locations.
  virtual std::shared_ptr<const Prepared> prepare(const Scenario& s, std::vector<std::string>* warnings) const = 0;
  /// Checks between a built scenario and a method (e.g. a symmetric-only solver on asymmetric costs).
  virtual void check_run(const Prepared&, const std::string& /*method*/, const InputError::Where& /*method_where*/) const {}
  /// One run: the row's metric fields and "status" ("ok", or "failed" with "message"); nullopt when `cancel`
  /// stopped it midway. Exceptions thrown inside are turned into failed rows by the caller.
  virtual std::optional<nlohmann::json> execute(const Prepared& prepared, const RunRequest& request) const = 0;
  /// The row metrics a summary table shows first (`pickopt run`, `pickopt report`).
  virtual std::vector<std::string> headline_metrics() const { return {"cost", "runtime_s"}; }
};

/// "gap": one definition everywhere (core/gap.hpp), its column naming the reference.
using pickopt::gap;

using TaskRegistry = Registry<std::shared_ptr<const Task>>;
/// Every task shipped with pickopt (tasks.cpp).
const TaskRegistry& tasks();

/// check_method's remapping for a factory `make(settings)`: an InputError about one option ("option" file, from an
/// options struct's cross-field rule) is moved to that setting's line, else to `fallback`.
void check_settings_at(const std::function<void(const Settings&)>& make, const Settings& settings,
                       const InputError::Where& fallback);

}  // namespace pickopt::experiments
