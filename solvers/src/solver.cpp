#include "pickopt/solvers/solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pickopt/core/errors.hpp"

namespace pickopt::solvers {

std::string to_string(Termination t) {
  switch (t) {
    case Termination::Completed: return "completed";
    case Termination::MaxEvaluations: return "max_evaluations";
    case Termination::MaxTime: return "max_time";
    case Termination::TargetReached: return "target_reached";
    case Termination::ProvenOptimal: return "proven_optimal";
    case Termination::Failed: return "failed";
    case Termination::Cancelled: return "cancelled";
  }
  return "unknown";
}

Progress::Progress(const Budget& budget) : budget_(budget), t0_(std::chrono::steady_clock::now()), last_read_(t0_) {}

double Progress::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

Budget Progress::remaining() const {
  Budget b = budget_;
  b.target_cost = -std::numeric_limits<double>::infinity();
  if (b.max_time_s > 0) b.max_time_s = std::max(1e-9, b.max_time_s - elapsed_s());
  if (b.max_evaluations > 0) b.max_evaluations = evaluations_ >= b.max_evaluations ? 1 : b.max_evaluations - evaluations_;
  return b;
}

bool Progress::should_stop() {
  if (stopped_) return true;
  if (budget_.max_evaluations > 0 && evaluations_ >= budget_.max_evaluations) {
    termination_ = Termination::MaxEvaluations;
    stopped_ = true;
  } else if (best_ <= budget_.target_cost) {
    termination_ = Termination::TargetReached;
    stopped_ = true;
  } else if ((++checks_ & check_mask_) == 0) {
    // The clock and the cancel flag are read every check_mask_ + 1 checks, adapted so that reads come every 0.1-1 ms
    // whatever a check costs: the first check reads it, cheap checks (an SA move, ~25 ns) move to every 256th, and
    // dear ones (an ascent iteration on 2000 nodes, ~1 ms) back to every one (with a fixed 256, a bound on 1000
    // asymmetric nodes overran its 0.1 s by 0.34 s).
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last_read_).count();
    last_read_ = now;
    if (since < 1e-4 && check_mask_ < 255u) check_mask_ = check_mask_ * 2 + 1;
    else if (since > 1e-3 && check_mask_ > 0) check_mask_ >>= 1;
    if (budget_.cancel && budget_.cancel->load(std::memory_order_relaxed)) {
      termination_ = Termination::Cancelled;
      stopped_ = true;
    } else if (budget_.max_time_s > 0 && std::chrono::duration<double>(now - t0_).count() >= budget_.max_time_s) {
      termination_ = Termination::MaxTime;
      stopped_ = true;
    }
  }
  return stopped_;
}

void Progress::improved(double cost) {
  if (cost < best_) {
    best_ = cost;
    trace_.push_back({evaluations_, elapsed_s(), cost});
  }
}

SolverResult Progress::finish(std::vector<int> order, double cost, Termination default_reason) {
  SolverResult r;
  r.order = std::move(order);
  r.cost = cost;
  r.evaluations = evaluations_;
  r.runtime_s = elapsed_s();
  r.termination = stopped_ ? termination_ : default_reason;
  improved(cost);
  r.trace = trace_;
  return r;
}

void SolverRegistry::add(SolverInfo info, Factory factory) {
  registry_.add({info.name, info.summary, info.options, info.capabilities}, std::move(factory));
  remember(registry_.info(info.name));
}

void SolverRegistry::remember(const Base::Info& info) {
  infos_.push_back({info.name, info.summary, info.extra, info.options});
}

const SolverInfo& SolverRegistry::info(const std::string& name, const InputError::Where& where) const {
  registry_.info(name, where);  // an unknown name throws here, listing the registered ones
  return *std::find_if(infos_.begin(), infos_.end(), [&](const SolverInfo& i) { return i.name == name; });
}

std::unique_ptr<Solver> SolverRegistry::create(const std::string& name, const Settings& settings,
                                               const InputError::Where& where) const {
  return registry_.create(name, settings, where);
}

namespace {
std::string asymmetric_solvers(const SolverRegistry& registry) {
  std::string s;
  for (const auto& i : registry.list())
    if (i.capabilities.asymmetric) s += (s.empty() ? "" : ", ") + i.name;
  return s;
}

/// A result found on a model's pairwise proxy, re-scored with the model's true sequence cost. The solver's proof,
/// bound and trace are about the proxy: a proof is only reported for the objective that was proven, so the proof
/// survives only when the proxy is a relaxation and the true cost meets the proxy's certified bound; the bound
/// survives only for a relaxation; the trace (in the proxy's units) is dropped.
void rescore(const SequencingProblem& problem, SolverResult& r) {
  const double proxy_cost = r.cost;
  r.cost = problem.model->sequence_cost(r.order, problem.closed());
  r.metrics["proxy_cost"] = proxy_cost;
  if (!problem.model->pairwise_relaxation()) r.lower_bound = -std::numeric_limits<double>::infinity();
  r.lower_bound = std::min(r.lower_bound, r.cost);
  const double tol = 1e-9 * std::max(1.0, std::abs(r.cost));
  r.proven_optimal = std::isfinite(r.lower_bound) && r.cost <= r.lower_bound + tol;
  if (r.termination == Termination::ProvenOptimal && !r.proven_optimal) r.termination = Termination::Completed;
  r.trace.clear();
  if (!r.message.empty()) r.message += "; ";
  r.message += r.proven_optimal ? "re-scored with the true cost, which meets the proxy's certified bound"
                                : "re-scored with the true cost; the proxy's proof and trace do not carry over";
}

}  // namespace

SolverResult run_solver(const SolverRegistry& registry, const std::string& name, const Settings& settings,
                        const SequencingProblem& problem, const Budget& budget, std::uint64_t seed,
                        std::uint64_t stream, const InputError::Where& where) {
  const SolverInfo& info = registry.info(name, where);
  if (!info.capabilities.asymmetric && !problem.symmetric) {
    const bool given = !where.file.empty() || !where.key.empty();
    throw InputError(given ? where : InputError::Where{problem.name, 0, "solver"}, name,
                     "this solver accepts only symmetric costs and the problem is asymmetric",
                     "a solver that accepts asymmetric costs: " + asymmetric_solvers(registry));
  }
  const auto solver = registry.create(name, settings, where);  // option errors surface before any run
  Rng rng(seed, stream);
  SolverResult r;
  try {
    r = solver->solve(problem, budget, rng);
  } catch (const InputError&) {
    throw;  // a refusal of the problem itself (too large, ...) is the user's to fix
  } catch (const InfeasibleError&) {
    throw;
  } catch (const std::exception& e) {
    r = SolverResult{};
    r.termination = Termination::Failed;
    r.message = e.what();
    return r;
  }
  if (const std::string why = route_violation(problem, r.order); !why.empty()) {
    r.termination = Termination::Failed;
    r.message = "solver returned an invalid route: " + why;
    return r;
  }
  if (problem.model && !problem.model->pairwise_exact()) rescore(problem, r);
  return r;
}

}  // namespace pickopt::solvers
