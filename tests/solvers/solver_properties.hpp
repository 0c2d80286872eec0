#pragma once
// Property helpers shared by the solver tests (STYLE.md practice 9): problem generators, "the result is a
// valid route with its stated cost", "same seed gives the same result", and a brute-force reference optimum.
// Used by test_heuristics.cpp, test_local_search.cpp and the exact-solver tests; keep the signatures stable.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "pickopt/core/fruits.hpp"
#include "pickopt/core/rng.hpp"
#include "pickopt/core/sequencing.hpp"
#include "pickopt/solvers/solver.hpp"

namespace pickopt::test {

/// Start and end rules of a problem (start = -1: any; end_node only for EndRule::Fixed).
struct RouteRules {
  int start = -1;
  EndRule end = EndRule::Closed;
  int end_node = -1;
  std::string name;  ///< for test messages, e.g. "closed", "free+start"
};

/// Every start/end combination a solver must handle natively, for n nodes (fixed nodes chosen inside 0..n-1;
/// combinations impossible for small n, like a fixed end different from the start when n = 1, are left out).
inline std::vector<RouteRules> all_route_rules(std::size_t n) {
  const int last = static_cast<int>(n) - 1;
  const int mid = static_cast<int>(n) / 2;
  std::vector<RouteRules> out{
      {-1, EndRule::Closed, -1, "closed"},
      {mid, EndRule::Closed, -1, "closed+start"},
      {-1, EndRule::Free, -1, "free"},
      {0, EndRule::Free, -1, "free+start"},
  };
  if (n >= 2) {
    out.push_back({-1, EndRule::Fixed, mid, "fixed-end"});
    out.push_back({0, EndRule::Fixed, last, "start+fixed-end"});
    out.push_back({last, EndRule::Fixed, 0, "start+fixed-end-reversed"});
  }
  return out;
}

/// n x n random costs in [1, 100) drawn from Rng(seed); symmetric or independently asymmetric (d(i,j) and
/// d(j,i) uncorrelated, like the energy model of issue 3). Diagonal 0.
inline std::vector<double> random_cost_matrix(std::size_t n, bool symmetric, std::uint64_t seed) {
  Rng rng(seed, 7);
  std::vector<double> m(n * n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      if (symmetric && j < i) {
        m[i * n + j] = m[j * n + i];
        continue;
      }
      m[i * n + j] = std::floor(rng.uniform(1.0, 100.0) * 100.0) / 100.0;
    }
  return m;
}

/// A random matrix problem under `rules`.
inline SequencingProblem random_problem(std::size_t n, bool symmetric, const RouteRules& rules, std::uint64_t seed) {
  auto model = std::make_shared<MatrixCost>(n, random_cost_matrix(n, symmetric, seed));
  return make_problem(model, std::string(symmetric ? "sym" : "asym") + std::to_string(n) + "-" + rules.name,
                      rules.start, rules.end, rules.end_node);
}

/// Euclidean fruit distances with a direction-dependent factor in [1, 1.2): nearly symmetric, asymmetric.
inline SequencingProblem nearly_symmetric(std::size_t n, std::uint64_t seed, int start = -1, EndRule end = EndRule::Closed) {
  const auto fruits = generate_fruits_disc(n, 0.8, 0.6, seed);
  Rng rng(seed, 9);
  std::vector<double> m(n * n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      if (i != j) m[i * n + j] = (fruits[i].position_m - fruits[j].position_m).head<2>().norm() * (1.0 + 0.2 * rng.uniform());
  return make_problem(std::make_shared<MatrixCost>(n, m), "near" + std::to_string(n), start, end);
}

/// The result is a valid route for `p` (permutation, start/end honoured) and its cost equals route_cost.
inline ::testing::AssertionResult is_valid_result(const SequencingProblem& p, const solvers::SolverResult& r,
                                                  double rel_tol = 1e-9) {
  if (r.termination == solvers::Termination::Failed)
    return ::testing::AssertionFailure() << "run failed: " << r.message;
  if (const std::string why = route_violation(p, r.order); !why.empty())
    return ::testing::AssertionFailure() << "invalid route on " << p.name << ": " << why;
  const double exact = route_cost(p, r.order);
  if (!(std::abs(exact - r.cost) <= rel_tol * std::max(1.0, std::abs(exact))))
    return ::testing::AssertionFailure() << "reported cost " << r.cost << " differs from route_cost " << exact << " on "
                                         << p.name;
  return ::testing::AssertionSuccess();
}

/// Two results are identical (same order, bit-identical cost and evaluation count).
inline ::testing::AssertionResult same_result(const solvers::SolverResult& a, const solvers::SolverResult& b) {
  if (a.order != b.order) return ::testing::AssertionFailure() << "orders differ";
  if (a.cost != b.cost) return ::testing::AssertionFailure() << "costs differ: " << a.cost << " vs " << b.cost;
  if (a.evaluations != b.evaluations)
    return ::testing::AssertionFailure() << "evaluation counts differ: " << a.evaluations << " vs " << b.evaluations;
  return ::testing::AssertionSuccess();
}

/// Run a built-in solver by name once with `seed` (through run_solver, as the CLI does).
inline solvers::SolverResult run_builtin(const std::string& name, const SequencingProblem& p, std::uint64_t seed,
                                         const Settings& settings = {}, const solvers::Budget& budget = {}) {
  return solvers::run_solver(solvers::SolverRegistry::builtin(), name, settings, p, budget, seed);
}

/// Names of the built-in solvers whose registry entry satisfies `keep` (all when none), in registration order:
/// property tests iterate these, so a newly registered solver cannot skip them.
inline std::vector<std::string> builtin_solvers(bool (*keep)(const solvers::SolverInfo&) = nullptr) {
  std::vector<std::string> out;
  for (const auto& info : solvers::SolverRegistry::builtin().list())
    if (!keep || keep(info)) out.push_back(info.name);
  return out;
}
inline bool is_exact(const solvers::SolverInfo& info) { return info.capabilities.exact; }
inline bool is_heuristic(const solvers::SolverInfo& info) { return !info.capabilities.exact; }

/// A gtest parameter name for a registry name ("aco-pso" -> "aco_pso", "2opt" -> "s2opt").
inline std::string param_name(std::string s) {
  for (char& ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s.empty() || std::isdigit(static_cast<unsigned char>(s[0])) ? "s" + s : s;
}

/// Settings from "key=value" strings (where = option key, for error messages).
inline Settings settings_of(const std::vector<std::string>& kv) {
  Settings s;
  for (const auto& t : kv) s.push_back(parse_setting(t, {"test", 0, "--set"}));
  return s;
}

/// Optimum by enumerating every route (n <= 10): the independent reference for exact and heuristic tests.
inline double brute_force_optimum(const SequencingProblem& p) {
  const int n = static_cast<int>(p.n);
  if (n > 10) throw std::logic_error("brute_force_optimum: n > 10");
  std::vector<int> order(p.n);
  std::iota(order.begin(), order.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    if (p.start >= 0 && order.front() != p.start) continue;
    if (p.end == EndRule::Fixed && order.back() != p.end_node) continue;
    best = std::min(best, route_cost(p, order));
  } while (std::next_permutation(order.begin(), order.end()));
  return best;
}

}  // namespace pickopt::test
