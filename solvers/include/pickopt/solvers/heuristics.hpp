#pragma once
// The heuristic sequencing solvers: `random`, `nearest`, `sa` (Zhang et al. 2024 section 4.2), `aco-pso`
// (Ma et al. 2023 section 4.1) and the local searches `2opt`, `oropt`, `ls`. Each is a small type behind the
// plugin interface of solver.hpp, registered in heuristics_registry.cpp. All accept asymmetric costs and
// every end rule natively (closed tour, free end, fixed end, with or without a fixed start).
#include <cstdint>
#include <string>
#include <utility>

#include "pickopt/core/options.hpp"
#include "pickopt/solvers/local_search.hpp"
#include "pickopt/solvers/solver.hpp"

namespace pickopt::solvers {

// ---- random -------------------------------------------------------------------------------------------
struct RandomOptions {
  int samples = 1;  ///< random routes drawn; the best is returned
  static const OptionTable<RandomOptions>& table();
  void validate() const {}
};

/// The papers' baseline: a random traversal (Zhang et al. 2024 Fig. 19, "before optimisation").
class RandomSolver final : public Solver {
 public:
  static constexpr const char* kName = "random";
  static constexpr const char* kSummary = "random traversal (the papers' baseline): best of `samples` random routes";
  static Capabilities capabilities() { return {.asymmetric = true, .stochastic = true, .exact = false, .evaluation = kUnitRoute}; }
  using Options = RandomOptions;
  explicit RandomSolver(Options o) : o_(validated(std::move(o))) {}
  SolverResult solve(const SequencingProblem& p, const Budget& budget, Rng& rng) const override;

 private:
  Options o_;
};

// ---- nearest --------------------------------------------------------------------------------------------
struct NearestOptions {
  int starts = 0;  ///< start nodes tried when the start is free (0 = automatic, see auto_starts); the best is kept
  /// Starts for starts = 0: every node while n^3 <= 1e8 (n <= 464), else floor(1e8 / n^2) evenly spread (>= 1),
  /// so the default stays near a second on any size (each start costs O(n^2)).
  static std::size_t auto_starts(std::size_t n);
  static const OptionTable<NearestOptions>& table();
  void validate() const {}
};

/// Greedy nearest neighbour from the start, or the best over several start nodes when none is fixed.
class NearestSolver final : public Solver {
 public:
  static constexpr const char* kName = "nearest";
  static constexpr const char* kSummary = "nearest neighbour from the start (best over start nodes when free)";
  static Capabilities capabilities() { return {.asymmetric = true, .stochastic = false, .exact = false, .evaluation = kUnitRoute}; }
  using Options = NearestOptions;
  explicit NearestSolver(Options o) : o_(validated(std::move(o))) {}
  SolverResult solve(const SequencingProblem& p, const Budget& budget, Rng& rng) const override;

 private:
  Options o_;
};

// ---- sa ---------------------------------------------------------------------------------------------------
struct SaOptions {
  double Ts = 3000;           ///< initial temperature (Zhang et al. 2024 4.2 (1), Fig. 16)
  double Tf = 0.02;           ///< end temperature (Zhang 4.2, Tables 2-4)
  double alpha = 0.99;        ///< geometric cooling T <- alpha T (Zhang 4.2 (3), Table 4)
  int M = 150;                ///< moves per temperature (Zhang 4.2 (2), Fig. 17)
  double p_insertion = 1.0;   ///< relative weight of the insertion move (Zhang 4.2 step (2))
  double p_exchange = 1.0;    ///< relative weight of the exchange move
  double p_reversal = 1.0;    ///< relative weight of the reversal move
  int stagnation = 0;         ///< stop after this many temperatures without a better best (0 = off, pure Tf rule)
  std::string polish = "none";  ///< local search applied to the best route at the end
  static const OptionTable<SaOptions>& table();
  void validate() const;  ///< Ts > Tf, some move weight > 0
};

/// Zhang et al.'s simulated annealing: random initial route; per temperature M perturbations by insertion,
/// exchange or reversal, each accepted by the Metropolis rule exp(-delta/T); T <- alpha T until T < Tf.
/// Moves are scored by their O(1) cost change (O(segment) for a reversal on asymmetric costs).
/// Metrics: "best_step" (temperature step, from 1, at which the best was found; 0 when the initial
/// route stayed best), "temperature_steps" (steps executed), "stagnated" (1 when the stagnation rule stopped it),
/// "accepted_moves", "sa_cost" (best before polish), "tracking_error" (|tracked - recomputed| cost of the
/// final current route, a self-check of the deltas).
class SaSolver final : public Solver {
 public:
  static constexpr const char* kName = "sa";
  static constexpr const char* kSummary =
      "simulated annealing of Zhang et al. 2024 (insertion/exchange/reversal, Metropolis, geometric cooling)";
  static Capabilities capabilities() { return {.asymmetric = true, .stochastic = true, .exact = false, .evaluation = kUnitMove}; }
  using Options = SaOptions;
  explicit SaSolver(Options o) : o_(validated(std::move(o))) {}
  SolverResult solve(const SequencingProblem& p, const Budget& budget, Rng& rng) const override;

 private:
  Options o_;
};

// ---- aco-pso ----------------------------------------------------------------------------------------------
struct AcoPsoOptions {
  // particle-swarm stage (Ma et al. 2023 4.1, velocity and position updates)
  int swarm = 30;                ///< particles
  int pso_iterations = 100;      ///< PSO iterations
  double inertia = 0.729;        ///< omega
  double c1 = 1.49445;           ///< cognitive learning factor
  double c2 = 1.49445;           ///< social learning factor
  double vmax = 1.0;             ///< velocity clamp per key
  // cross-mutation of the particles with the smaller fitness values (Ma 4.1, named without a formula)
  bool cross_mutation = true;    ///< after each PSO iteration, cross (OX) and mutate (inversion) the worst particles
  double cross_fraction = 0.5;   ///< share of the swarm, worst current routes, that is cross-mutated
  double mutation_rate = 1.0;    ///< probability that a crossed particle is also mutated
  int pso_elite = 5;             ///< best distinct PSO routes seeding the pheromone matrix
  // ant-colony stage (Ma et al. 2023 eqs. 4-6: Ant System)
  int ants = 0;                  ///< ants per iteration (0 = n)
  int aco_iterations = 100;      ///< ACO iterations
  double alpha = 1.0;            ///< pheromone exponent
  double beta = 5.0;             ///< heuristic exponent, eta = 1/d
  double rho = 0.5;              ///< evaporation
  double Q = 1.0;                ///< deposit constant, an ant deposits Q/L on its edges
  int candidates = 20;           ///< candidate list per node (nearest by d)
  // hybrid ant position update X(t+1) = X(t) + eta dT + eta' d(eta) (Ma 4.1 (1)), read as guided relocations
  bool hybrid_update = true;     ///< move each built route toward edges of high pheromone change and heuristic
  double eta = 1.0;              ///< Ma's eta: weight of the (normalised) pheromone change dT
  double eta_prime = 5.0;        ///< Ma's eta': weight of the (normalised) heuristic information 1/d
  int hybrid_moves = 0;          ///< relocations per ant and iteration (0 = one full pass over the route)
  std::string polish = "none";   ///< local search applied to the best route at the end
  static const OptionTable<AcoPsoOptions>& table();
  void validate() const {}
};

/// Ma et al.'s hybrid ant colony - particle swarm optimisation (section 4.1, Fig. 7): a PSO stage on a
/// random-key encoding (a particle is a real vector, one key per free node; sorting the keys gives the
/// route), whose worst particles are cross-mutated each iteration (order crossover with a better particle's
/// best route, inversion mutation), makes a coarse search whose best distinct routes initialise the pheromone
/// matrix of an Ant System stage (transition rule eq. 4, eta = 1/d, evaporation and Q/L deposits eqs. 5-6) in
/// which every built route is then moved by Ma's hybrid position update (guided relocations toward edges of
/// high pheromone change and high 1/d) before it is evaluated and deposits. The discrete readings of what Ma
/// leave open are documented in aco_pso.cpp and in the option docs; cross_mutation=false and
/// hybrid_update=false give the plain PSO-seeded Ant System (ablation). Pheromone is directional on asymmetric
/// costs. Metrics: "pso_cost" (best of the PSO stage), "aco_cost" (before polish), "cross_mutations"
/// (particles crossed), "guided_moves" (relocations applied by the position update).
class AcoPsoSolver final : public Solver {
 public:
  static constexpr const char* kName = "aco-pso";
  static constexpr const char* kSummary =
      "hybrid ant colony / particle swarm of Ma et al. 2023 (cross-mutated PSO seeds the pheromone; guided ant moves)";
  static Capabilities capabilities() { return {.asymmetric = true, .stochastic = true, .exact = false, .evaluation = kUnitRoute}; }
  using Options = AcoPsoOptions;
  explicit AcoPsoSolver(Options o) : o_(validated(std::move(o))) {}
  SolverResult solve(const SequencingProblem& p, const Budget& budget, Rng& rng) const override;

 private:
  Options o_;
};

// ---- 2opt, oropt, ls --------------------------------------------------------------------------------------
struct LocalSearchOptions {
  int neighbours = 10;            ///< candidate list length k
  std::string init = "nearest";   ///< initial route: nearest neighbour, random, or assignment (then nearest neighbour)
  int starts = 1;                 ///< initial routes (distinct nearest-neighbour starts, or random ones)
  int kicks = -1;                 ///< iterated local search: double-bridge kicks per start (0 = plain LS, -1 = 10 n)
  int kick_segment = 100;         ///< longest segment a kick moves
  int lk_depth = 5;               ///< `ls` only, symmetric closed tours: Lin-Kernighan depth (1 = 2-opt)
  int or3opt = 1;                 ///< `ls` only: also Or-3opt segment exchanges (1) or not (0)
  int stall = 0;                  ///< end a start's kicks after this many kicks without a better route (0 = never)
  int agree = 0;                  ///< 1: end the starts once two of them end at the same cost
  static const OptionTable<LocalSearchOptions>& table();
  void validate() const {}
};

/// Shared implementation of the three local-search solvers.
SolverResult solve_local_search(const SequencingProblem& p, const Budget& budget, Rng& rng,
                                const LocalSearchOptions& o, LocalSearchMoves moves);

/// Local search from nearest-neighbour (or random) routes with the moves of `Moves`; see local_search.hpp.
template <LocalSearchMoves Moves>
class LocalSearchSolver final : public Solver {
 public:
  static constexpr const char* kName = Moves == LocalSearchMoves::TwoOpt ? "2opt"
                                       : Moves == LocalSearchMoves::OrOpt ? "oropt"
                                                                          : "ls";
  static constexpr const char* kSummary =
      Moves == LocalSearchMoves::TwoOpt ? "2-opt local search with neighbour lists"
      : Moves == LocalSearchMoves::OrOpt ? "Or-opt local search (segments of 1-3 nodes, both orientations)"
                                         : "Lin-Kernighan (symmetric closed tours) or 2-opt + Or-3opt, with Or-opt, iterated with 10 n kicks";
  /// Deterministic for kicks=0 and init=nearest; kicks (the default: 10 n) and init=random use the Rng.
  static Capabilities capabilities() { return {.asymmetric = true, .stochastic = true, .exact = false, .evaluation = kUnitMove}; }
  using Options = LocalSearchOptions;
  explicit LocalSearchSolver(Options o) : o_(validated(std::move(o))) {}
  SolverResult solve(const SequencingProblem& p, const Budget& budget, Rng& rng) const override {
    return solve_local_search(p, budget, rng, o_, Moves);
  }

 private:
  Options o_;
};

using TwoOptSolver = LocalSearchSolver<LocalSearchMoves::TwoOpt>;
using OrOptSolver = LocalSearchSolver<LocalSearchMoves::OrOpt>;
using LsSolver = LocalSearchSolver<LocalSearchMoves::Both>;

}  // namespace pickopt::solvers
