#pragma once
// The plugin solver interface (STYLE.md practices 1-6): a solver is a small type with one method,
//   SolverResult solve(const SequencingProblem&, const Budget&, Rng&) const,
// an options struct declared once with pickopt::OptionTable, and a registration line in builtin.cpp
// (the one registry convention of core/registry.hpp).
// Solvers never print: they report through the result (and its convergence trace).
#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/options.hpp"
#include "pickopt/core/registry.hpp"
#include "pickopt/core/rng.hpp"
#include "pickopt/core/sequencing.hpp"

namespace pickopt::solvers {

/// One budget for every solver (NLopt style), so comparisons are fair. Zero means "no limit".
struct Budget {
  std::uint64_t max_evaluations = 0;  ///< cost evaluations (a move's O(1) delta counts as one)
  double max_time_s = 0;              ///< wall time
  double target_cost = -std::numeric_limits<double>::infinity();  ///< stop once cost <= target
  /// Set by the caller (e.g. on Ctrl-C) to stop a run early; read every 256 budget checks. Not owned.
  const std::atomic<bool>* cancel = nullptr;
  bool limited() const {
    return max_evaluations > 0 || max_time_s > 0 || target_cost > -std::numeric_limits<double>::infinity() || cancel;
  }
};

enum class Termination {
  Completed,       ///< the algorithm's own stopping rule (e.g. T < Tf, local optimum, iterations done)
  MaxEvaluations,
  MaxTime,
  TargetReached,
  ProvenOptimal,   ///< exact solver finished with a proof
  Cancelled,       ///< the caller's cancel flag stopped the run (the result is the best so far)
  Failed,          ///< an error inside the run (recorded, the sweep goes on)
};
std::string to_string(Termination t);

struct TracePoint {
  std::uint64_t evaluations = 0;
  double time_s = 0;
  double cost = 0;
};

struct SolverResult {
  std::vector<int> order;  ///< node indices (0-based) of the route
  double cost = std::numeric_limits<double>::infinity();
  std::uint64_t evaluations = 0;
  double runtime_s = 0;
  Termination termination = Termination::Completed;
  std::string message;
  double lower_bound = -std::numeric_limits<double>::infinity();  ///< certified bound; -inf when none
  bool proven_optimal = false;
  std::vector<TracePoint> trace;           ///< every improvement of the best cost
  std::map<std::string, double> metrics;   ///< solver-specific columns, e.g. "best_step"
};

struct Capabilities {
  bool asymmetric = true;   ///< accepts d(i,j) != d(j,i); otherwise refuses such a problem with an error
  bool stochastic = true;   ///< uses the Rng
  bool exact = false;       ///< returns proven optima when it finishes
  /// What one counted evaluation is for this solver (issue 13: evaluations of different solvers are different
  /// amounts of work, so --max-evaluations and evaluations/s compare like with like only within one unit; time
  /// budgets are the primary comparison across solvers). Printed by `pickopt solvers` and in result rows.
  const char* evaluation = "move";
};
/// The evaluation units solvers declare (Capabilities::evaluation).
inline constexpr const char* kUnitMove = "move";    ///< one O(1) cost change of a local move
inline constexpr const char* kUnitRoute = "route";  ///< one complete route built and costed (O(n) or more)
inline constexpr const char* kUnitDpState = "dp-extension";  ///< one Held-Karp state extended by one node
inline constexpr const char* kUnitBound = "bound+move";  ///< bnb: a node bound (1-tree / assignment), plus the
                                                         ///< incumbent search's moves
inline constexpr const char* kUnitDelegated = "delegated";  ///< auto: the unit of the method its rule picked

class Solver {
 public:
  virtual ~Solver() = default;
  virtual SolverResult solve(const SequencingProblem& problem, const Budget& budget, Rng& rng) const = 0;
};

/// Book-keeping every solver shares: counts evaluations, watches the budget, records the trace.
class Progress {
 public:
  explicit Progress(const Budget& budget);
  /// Count `k` evaluations. Cheap; call once per candidate evaluated.
  void count(std::uint64_t k = 1) { evaluations_ += k; }
  /// True when the budget is exhausted or the target reached; sets the termination reason.
  bool should_stop();
  /// Record a new best cost (adds a trace point; target check uses it).
  void improved(double cost);
  double best() const { return best_; }
  std::uint64_t evaluations() const { return evaluations_; }
  double elapsed_s() const;
  /// What is left of the budget (time and evaluations, the same cancel flag, no target), for a nested search
  /// whose evaluations the caller adds back with count().
  Budget remaining() const;
  Termination termination() const { return termination_; }
  /// Fill the common fields of a result (order, cost, evaluations, runtime, termination, trace).
  SolverResult finish(std::vector<int> order, double cost, Termination default_reason = Termination::Completed);

 private:
  Budget budget_;
  std::chrono::steady_clock::time_point t0_;
  std::uint64_t evaluations_ = 0;
  std::uint64_t checks_ = 0;
  std::uint64_t check_mask_ = 0;  ///< the clock is read when (checks_ & check_mask_) == 0 (adapted; see should_stop)
  std::chrono::steady_clock::time_point last_read_;
  double best_ = std::numeric_limits<double>::infinity();
  bool stopped_ = false;
  Termination termination_ = Termination::Completed;
  std::vector<TracePoint> trace_;
};

/// What `pickopt solvers` lists of one solver (Registry::Info with the capabilities under their own name).
struct SolverInfo {
  std::string name;
  std::string summary;
  Capabilities capabilities;
  std::vector<OptionInfo> options;
};

/// Solvers by name: a pickopt::Registry<std::unique_ptr<Solver>, Capabilities> (core/registry.hpp). Unknown names
/// are InputErrors at the location the caller gives (did-you-mean); unknown options and bad values at the setting's.
class SolverRegistry {
 public:
  using Base = Registry<std::unique_ptr<Solver>, Capabilities>;
  using Factory = Base::Factory;

  SolverRegistry() : registry_("solver") {}

  /// Register by hand. A name registered twice is a programming error (std::logic_error).
  void add(SolverInfo info, Factory factory);

  /// Register a solver type S following the convention of core/registry.hpp: static constexpr const char* kName,
  /// kSummary; struct Options (static const OptionTable<Options>& table(), optional void validate() const);
  /// explicit S(Options). Capabilities are detected: static Capabilities capabilities() when S declares it, else
  /// the defaults (asymmetric, stochastic, not exact).
  template <class S>
  void add() {
    Capabilities caps;
    if constexpr (requires { S::capabilities(); }) caps = S::capabilities();
    registry_.add<S>(caps);
    remember(registry_.info(S::kName));
  }

  /// `where` is the location of the name (a descriptor's file:line: key, a command-line option); when empty, the
  /// error names the key "solver".
  std::unique_ptr<Solver> create(const std::string& name, const Settings& settings = {},
                                 const InputError::Where& where = {}) const;
  const SolverInfo& info(const std::string& name, const InputError::Where& where = {}) const;
  bool contains(const std::string& name) const { return registry_.contains(name); }
  std::vector<SolverInfo> list() const { return {infos_.begin(), infos_.end()}; }
  /// "a, b, c" in registration order.
  std::string names() const { return registry_.names(); }
  std::vector<std::string> name_list() const { return registry_.name_list(); }
  const Base& registry() const { return registry_; }

  /// Every solver shipped with pickopt (registered in solvers/src/builtin.cpp).
  static const SolverRegistry& builtin();

 private:
  void remember(const Base::Info& info);
  Base registry_;
  std::deque<SolverInfo> infos_;  ///< in registration order; a deque keeps references from info() valid
};

/// Run one solver on one problem with a per-run seed: checks capabilities (an asymmetric problem given to a
/// symmetric-only solver is an InputError), validates the returned route, re-scores it with the cost model
/// when that is not pairwise-exact, and turns exceptions thrown inside the run into a Failed result.
/// The run's random stream is Rng(seed, stream): a sweep passes (master seed, a hash of the run id), i.e.
/// Rng::for_run, so runs never share streams.
/// `where` is the location of the name, for an unknown name and for the capability refusal (default: the
/// problem's name, key "solver").
SolverResult run_solver(const SolverRegistry& registry, const std::string& name, const Settings& settings,
                        const SequencingProblem& problem, const Budget& budget, std::uint64_t seed,
                        std::uint64_t stream = 0, const InputError::Where& where = {});

}  // namespace pickopt::solvers
