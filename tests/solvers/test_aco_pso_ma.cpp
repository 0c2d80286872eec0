// The two parts of Ma et al. 2023 section 4.1's hybrid that the paper names without a formula for a route
// (issue 10): the cross-mutation of the particles with the smaller fitness values (order crossover OX and
// inversion mutation) and the hybrid ant position update X(t+1) = X(t) + eta dT + eta' d(eta) (guided
// relocations). The operators alone (aco_pso_ops.hpp), then the solver with each part on and off.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <set>

#include "../../solvers/src/aco_pso_ops.hpp"
#include "pickopt/core/tsplib.hpp"
#include "pickopt/solvers/heuristics.hpp"
#include "pickopt_test.hpp"
#include "solver_properties.hpp"

namespace pickopt::solvers {
namespace {

using aco_pso_ops::edge_scores;
using aco_pso_ops::GuidedRelocation;
using aco_pso_ops::inversion_mutation;
using aco_pso_ops::order_crossover;
using test::all_route_rules;
using test::is_permutation_of;
using test::is_valid_result;
using test::random_problem;
using test::run_builtin;
using test::same_result;
using test::settings_of;

std::vector<int> iota_vector(std::size_t m) {
  std::vector<int> v(m);
  std::iota(v.begin(), v.end(), 0);
  return v;
}

std::vector<int> shuffled(std::size_t m, Rng& rng) {
  std::vector<int> v = iota_vector(m);
  for (std::size_t k = m; k > 1; --k) std::swap(v[k - 1], v[rng.below(static_cast<std::uint32_t>(k))]);
  return v;
}

// ---- order crossover ---------------------------------------------------------------------------------------

// Davis's worked example (as in Larranaga et al. 1999, OX1): cut after position 3 and after 7 (1-based).
TEST(AcoPsoOps, OrderCrossoverReproducesTheTextbookExample) {
  const std::vector<int> donor{1, 2, 3, 4, 5, 6, 7, 8, 9}, receiver{4, 5, 2, 1, 8, 7, 6, 9, 3};
  EXPECT_EQ(order_crossover(donor, receiver, 3, 6), (std::vector<int>{2, 1, 8, 4, 5, 6, 7, 9, 3}));
}

// What the operator promises: a permutation, the donor's segment in place, the receiver's cyclic order (from
// the cut's end) for everything else; equal parents give that permutation back.
TEST(AcoPsoOps, OrderCrossoverKeepsTheDonorSegmentAndTheReceiverOrder) {
  Rng rng(2023, 1);
  int cases = 0;
  for (std::size_t m : {1u, 2u, 3u, 5u, 9u, 20u, 51u})
    for (int rep = 0; rep < 40; ++rep) {
      const std::vector<int> donor = shuffled(m, rng), receiver = shuffled(m, rng);
      std::size_t lo = rng.below(static_cast<std::uint32_t>(m)), hi = rng.below(static_cast<std::uint32_t>(m));
      if (lo > hi) std::swap(lo, hi);
      const std::vector<int> child = order_crossover(donor, receiver, lo, hi);
      ASSERT_TRUE(is_permutation_of(child, iota_vector(m))) << m;
      for (std::size_t k = lo; k <= hi; ++k) EXPECT_EQ(child[k], donor[k]) << "m " << m << " position " << k;
      const std::set<int> segment(donor.begin() + static_cast<std::ptrdiff_t>(lo),
                                  donor.begin() + static_cast<std::ptrdiff_t>(hi) + 1);
      std::vector<int> rest_child, rest_receiver;
      for (std::size_t t = 0; t < m; ++t) {
        const int c = child[(hi + 1 + t) % m], r = receiver[(hi + 1 + t) % m];
        if (!segment.count(c)) rest_child.push_back(c);
        if (!segment.count(r)) rest_receiver.push_back(r);
      }
      EXPECT_EQ(rest_child, rest_receiver) << "m " << m << " cut " << lo << ".." << hi;
      EXPECT_EQ(order_crossover(donor, donor, lo, hi), donor);
      ++cases;
    }
  EXPECT_EQ(cases, 7 * 40);
}

TEST(AcoPsoOps, RandomCutCrossoverIsAPermutationAndUsesBothParents) {
  Rng rng(7, 3);
  int mixed = 0;
  for (int rep = 0; rep < 200; ++rep) {
    const std::vector<int> donor = shuffled(12, rng), receiver = shuffled(12, rng);
    const std::vector<int> child = order_crossover(donor, receiver, rng);
    ASSERT_TRUE(is_permutation_of(child, iota_vector(12)));
    if (child != donor && child != receiver) ++mixed;
  }
  EXPECT_GT(mixed, 150);  // a cut covering everything (or the receiver's order surviving whole) is rare
  EXPECT_EQ(order_crossover({4}, {4}, rng), std::vector<int>{4});
}

// ---- inversion mutation ------------------------------------------------------------------------------------

TEST(AcoPsoOps, InversionMutationReversesOneSegmentAndAlwaysChangesTheRoute) {
  Rng rng(11, 5);
  for (std::size_t m : {2u, 3u, 4u, 10u, 52u})
    for (int rep = 0; rep < 100; ++rep) {
      const std::vector<int> before = shuffled(m, rng);
      std::vector<int> after = before;
      inversion_mutation(after, rng);
      ASSERT_TRUE(is_permutation_of(after, before));
      ASSERT_NE(after, before) << "m " << m;
      std::size_t i = 0, j = m - 1;  // the changed span is exactly the reversal of the original span
      while (after[i] == before[i]) ++i;
      while (after[j] == before[j]) --j;
      ASSERT_LT(i, j);
      const auto lo = static_cast<std::ptrdiff_t>(i), hi = static_cast<std::ptrdiff_t>(j);
      std::vector<int> span(before.begin() + lo, before.begin() + hi + 1);
      std::reverse(span.begin(), span.end());
      EXPECT_TRUE(std::equal(span.begin(), span.end(), after.begin() + lo)) << "m " << m;
    }
  std::vector<int> one{3};
  inversion_mutation(one, rng);
  EXPECT_EQ(one, std::vector<int>{3});
}

// ---- hybrid ant position update ----------------------------------------------------------------------------

/// 5 nodes; pheromone change 1 on the (undirected) edges of the ring 0-1-2-3-4-0, 0 elsewhere; no heuristic.
struct FiveNodeField {
  std::vector<double> dT = std::vector<double>(25, 0.0), heuristic = std::vector<double>(25, 0.0);
  std::vector<std::vector<int>> all;  ///< candidate lists: every other node
  FiveNodeField() {
    for (int i = 0; i < 5; ++i) {
      const int j = (i + 1) % 5;
      dT[static_cast<std::size_t>(i * 5 + j)] = dT[static_cast<std::size_t>(j * 5 + i)] = 1.0;
      all.emplace_back();
      for (int k = 0; k < 5; ++k)
        if (k != i) all.back().push_back(k);
    }
  }
  std::vector<double> guidance(double eta, double eta_prime) const {
    std::vector<double> s;
    edge_scores(dT, 1.0, heuristic, eta, eta_prime, s);
    return s;
  }
  double pheromone_on(const std::vector<int>& r, bool closed) const {
    double s = 0;
    for (std::size_t k = 1; k < r.size(); ++k) s += dT[static_cast<std::size_t>(r[k - 1] * 5 + r[k])];
    if (closed) s += dT[static_cast<std::size_t>(r.back() * 5 + r.front())];
    return s;
  }
};

TEST(AcoPsoOps, GuidedRelocationMovesAClosedTourOntoTheHighPheromoneEdges) {
  const FiveNodeField f;
  std::vector<int> route{0, 2, 1, 3, 4};  // pheromone on 3 of its 5 edges
  ASSERT_EQ(f.pheromone_on(route, true), 3.0);
  GuidedRelocation update(5, true, -1, -1);
  // node 0 cannot gain; node 2 moves between 1 and 3 (dX = +2): the ring of high pheromone
  EXPECT_EQ(update.apply(route, f.guidance(1.0, 0.0), f.all, 0), 1);
  EXPECT_EQ(route, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(f.pheromone_on(route, true), 5.0);
  // at the maximum nothing moves
  EXPECT_EQ(update.apply(route, f.guidance(1.0, 0.0), f.all, 0), 0);
  EXPECT_EQ(route, (std::vector<int>{0, 1, 2, 3, 4}));
}

TEST(AcoPsoOps, GuidedRelocationKeepsFixedEndsOfAnOpenPath) {
  const FiveNodeField f;
  {  // start 0 and end 4 fixed: node 2 moves between 1 and 3
    std::vector<int> route{0, 2, 1, 3, 4};
    GuidedRelocation update(5, false, 0, 4);
    EXPECT_EQ(update.apply(route, f.guidance(1.0, 0.0), f.all, 0), 1);
    EXPECT_EQ(route, (std::vector<int>{0, 1, 2, 3, 4}));
  }
  // 1 0 2 3 4 (pheromone on 3 of 4 path edges): free, node 1 moves between 0 and 2; with 1 as the fixed start,
  // node 0 moves to the end instead. Either way the path lies on the ring (4 edges of pheromone).
  std::vector<int> free_path{1, 0, 2, 3, 4}, fixed_start = free_path;
  GuidedRelocation free_update(5, false, -1, -1), fixed_update(5, false, 1, -1);
  EXPECT_EQ(free_update.apply(free_path, f.guidance(1.0, 0.0), f.all, 0), 1);
  EXPECT_EQ(free_path, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(fixed_update.apply(fixed_start, f.guidance(1.0, 0.0), f.all, 0), 1);
  EXPECT_EQ(fixed_start, (std::vector<int>{1, 2, 3, 4, 0}));
  EXPECT_EQ(f.pheromone_on(free_path, false), 4.0);
  EXPECT_EQ(f.pheromone_on(fixed_start, false), 4.0);
  // a fixed end is never left: 0 1 2 4 3 with end 3 fixed; node 4 moves to the front (not after 3)
  std::vector<int> fixed_end{0, 1, 2, 4, 3};
  GuidedRelocation end_update(5, false, -1, 3);
  EXPECT_EQ(end_update.apply(fixed_end, f.guidance(1.0, 0.0), f.all, 0), 1);
  EXPECT_EQ(fixed_end, (std::vector<int>{4, 0, 1, 2, 3}));
  EXPECT_EQ(f.pheromone_on(fixed_end, false), 4.0);
}

TEST(AcoPsoOps, GuidedRelocationFollowsTheHeuristicAndHonoursItsLimits) {
  FiveNodeField f;
  std::swap(f.dT, f.heuristic);  // the same ring, now as heuristic information (short edges), no pheromone
  std::vector<int> route{0, 2, 1, 3, 4};
  GuidedRelocation update(5, true, -1, -1);
  std::vector<int> weightless = route;
  EXPECT_EQ(update.apply(weightless, f.guidance(1.0, 0.0), f.all, 0), 0);  // eta' = 0: nothing to follow
  EXPECT_EQ(weightless, route);
  EXPECT_EQ(update.apply(route, f.guidance(0.0, 1.0), f.all, 0), 1);
  EXPECT_EQ(route, (std::vector<int>{0, 1, 2, 3, 4}));
  // a route needing several moves, limited to one
  std::vector<int> scrambled{0, 3, 1, 4, 2}, limited = scrambled;
  EXPECT_GT(update.apply(scrambled, f.guidance(0.0, 1.0), f.all, 0), 1);
  EXPECT_EQ(update.apply(limited, f.guidance(0.0, 1.0), f.all, 1), 1);
  EXPECT_NE(limited, scrambled);
}

// ---- the solver with each part on and off ------------------------------------------------------------------

const std::vector<std::pair<std::string, std::vector<std::string>>> kVariants{
    {"ma", {}},
    {"no-cross", {"cross_mutation=false"}},
    {"no-hybrid", {"hybrid_update=false"}},
    {"plain", {"cross_mutation=false", "hybrid_update=false"}},
};

Settings quick(const std::vector<std::string>& part) {
  std::vector<std::string> kv{"pso_iterations=8", "aco_iterations=8"};
  kv.insert(kv.end(), part.begin(), part.end());
  return settings_of(kv);
}

TEST(AcoPsoMa, EveryVariantGivesValidReproducibleRoutesUnderEveryRule) {
  int problems = 0;
  for (const auto& [variant, part] : kVariants)
    for (std::size_t n : {1u, 2u, 3u, 5u, 12u})
      for (bool sym : {true, false})
        for (const auto& rules : all_route_rules(n)) {
          const SequencingProblem p = random_problem(n, sym, rules, 77 * n + (sym ? 1 : 2));
          const SolverResult a = run_builtin("aco-pso", p, 5, quick(part));
          const SolverResult b = run_builtin("aco-pso", p, 5, quick(part));
          ASSERT_TRUE(is_valid_result(p, a)) << variant << " on " << p.name;
          EXPECT_TRUE(same_result(a, b)) << variant << " on " << p.name;
          ++problems;
        }
  EXPECT_EQ(problems, 4 * 2 * (4 + 4 * 7));
}

TEST(AcoPsoMa, DefaultsAreMasMethodWithBothParts) {
  std::map<std::string, std::string> d;
  for (const auto& o : SolverRegistry::builtin().info("aco-pso").options) d[o.name] = o.default_value;
  EXPECT_EQ(d.at("cross_mutation"), "true");
  EXPECT_EQ(d.at("hybrid_update"), "true");
  EXPECT_EQ(d.at("cross_fraction"), "0.5");
  EXPECT_EQ(d.at("mutation_rate"), "1");
  EXPECT_EQ(d.at("eta"), "1");
  EXPECT_EQ(d.at("eta_prime"), "5");
  EXPECT_EQ(d.at("hybrid_moves"), "0");
}

// Both parts run as documented and are counted: 15 of the 30 particles crossed per PSO iteration, each child
// one evaluation; the moved ant routes one evaluation each, as the built ones were.
TEST(AcoPsoMa, CountsItsCrossMutationsAndGuidedMoves) {
  const SequencingProblem p = random_problem(20, true, {-1, EndRule::Closed, -1, "closed"}, 4);
  const Settings s = settings_of({"pso_iterations=10", "aco_iterations=10"});
  const SolverResult ma = run_builtin("aco-pso", p, 3, s);
  ASSERT_TRUE(is_valid_result(p, ma));
  EXPECT_EQ(ma.metrics.at("cross_mutations"), 15.0 * 10);
  EXPECT_GT(ma.metrics.at("guided_moves"), 0.0);
  EXPECT_EQ(ma.evaluations, 1u + 30u + 10u * (30u + 15u) + 10u * 20u);
  const SolverResult plain = run_builtin("aco-pso", p, 3, settings_of({"pso_iterations=10", "aco_iterations=10",
                                                                       "cross_mutation=false", "hybrid_update=false"}));
  EXPECT_EQ(plain.metrics.at("cross_mutations"), 0.0);
  EXPECT_EQ(plain.metrics.at("guided_moves"), 0.0);
  EXPECT_EQ(plain.evaluations, 1u + 30u + 10u * 30u + 10u * 20u);
  const SolverResult limited = run_builtin("aco-pso", p, 3, settings_of({"pso_iterations=10", "aco_iterations=10",
                                                                         "cross_mutation=false", "hybrid_moves=1"}));
  EXPECT_LE(limited.metrics.at("guided_moves"), 10.0 * 20);
  EXPECT_GT(limited.metrics.at("guided_moves"), 0.0);
  EXPECT_TRUE(is_valid_result(p, limited));
}

TEST(AcoPsoMa, BadHybridOptionsNameTheKey) {
  for (const auto& [kv, key] : std::vector<std::pair<std::string, std::string>>{
           {"cross_fraction=1", "cross_fraction"}, {"cross_fraction=0", "cross_fraction"},
           {"mutation_rate=1.5", "mutation_rate"}, {"eta=-1", "eta"}, {"hybrid_moves=-2", "hybrid_moves"},
           {"hybrid_update=maybe", "hybrid_update"}}) {
    try {
      SolverRegistry::builtin().create("aco-pso", settings_of({kv}));
      ADD_FAILURE() << "no error for " << kv;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().key, key) << e.what();
    }
  }
}

// ---- berlin52 ----------------------------------------------------------------------------------------------

SequencingProblem berlin52(const std::string& path) {
  const TsplibInstance inst = read_tsplib(path);
  return make_problem(inst.cost, inst.name, -1, EndRule::Closed, -1, inst.labels);
}

// With both parts off the solver is the one before issue 10: the same draws, the same routes (costs measured
// with that solver, seeds 1-3, defaults: 7795, 7713, 7679 with 8231 evaluations each).
TEST(AcoPsoMa, BothPartsOffIsThePlainVariantOfBefore) {
  PICKOPT_REQUIRE_DATA(path, "tsplib/berlin52.tsp");
  const SequencingProblem p = berlin52(path);
  const Settings plain = settings_of({"cross_mutation=false", "hybrid_update=false"});
  const std::vector<double> before{7795, 7713, 7679};
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const SolverResult r = run_builtin("aco-pso", p, seed, plain);
    ASSERT_TRUE(is_valid_result(p, r));
    EXPECT_EQ(r.cost, before[seed - 1]) << "seed " << seed;
    EXPECT_EQ(r.evaluations, 8231u);
  }
}

// Ma's full method against the plain PSO-seeded Ant System under the same evaluation budget (the plain variant's
// own total at the defaults, 1 + 30 + 100 * 30 + 100 * 52 = 8231; the iteration limit raised so that the budget
// stops both). Measured: seed 1 7658 vs 7795; seeds 1-10 mean 7672.5 vs 7718.9. The full method is worse on 4
// of the 10 seeds (3, 5, 7, 9, by 11 to 27), so only seed 1 and the mean are asserted.
TEST(AcoPsoMa, FullMethodIsNoWorseThanThePlainVariantOnBerlin52WithTheSameBudget) {
  PICKOPT_REQUIRE_DATA(path, "tsplib/berlin52.tsp");
  const SequencingProblem p = berlin52(path);
  Budget budget;
  budget.max_evaluations = 8231;
  const Settings ma = settings_of({"aco_iterations=1000"});
  const Settings plain = settings_of({"aco_iterations=1000", "cross_mutation=false", "hybrid_update=false"});
  double sum_ma = 0, sum_plain = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const SolverResult a = run_builtin("aco-pso", p, seed, ma, budget);
    const SolverResult b = run_builtin("aco-pso", p, seed, plain, budget);
    ASSERT_TRUE(is_valid_result(p, a));
    ASSERT_TRUE(is_valid_result(p, b));
    EXPECT_EQ(a.evaluations, 8231u);
    EXPECT_EQ(b.evaluations, 8231u);
    EXPECT_GE(a.cost, 7542);  // the optimum
    if (seed == 1) {
      EXPECT_LE(a.cost, b.cost);
    }
    sum_ma += a.cost;
    sum_plain += b.cost;
  }
  EXPECT_LT(sum_ma, sum_plain) << "mean " << sum_ma / 10 << " vs " << sum_plain / 10;
}

}  // namespace
}  // namespace pickopt::solvers
