// Multi-arm allocation (issue 12; allocation/allocation.hpp) on Zhang's idealised row: arms 1 m apart, bases = homes
// at (k, 0), reach = disc of 0.8 m, n fruits uniform in the union of the discs (as tests/allocation).
//  BM_Allocate/<method>/<arms>/<n>: one iteration per fixed seed (5 instances), so Time is the mean time per
//    allocation; counters are means over the instances: spread (max - min fruits per arm), makespan (m),
//    proven (share proven optimal), and time_max_s (the slowest instance, s).
//  BM_MakespanStudy/<arms>/<n>: 10 seeds in one iteration; makespan (sharing: fruit, the anchor) against zhang-greedy as the method returns it
//    (its sequencer's tours) and against zhang-greedy's allocation with optimal (bnb) tours: mean and max
//    reduction (%), the share of instances where the greedy was already optimal (reduction < 1e-9), the share
//    proven, and the longest time to proof (s).
// Timing drifts on a shared machine: pin it (taskset -c 1) and quote ranges.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <string>

#include "pickopt/allocation/allocation.hpp"
#include "pickopt/core/rng.hpp"

namespace {

using namespace pickopt;
using namespace pickopt::allocation;

struct Method {
  const char* label;
  const char* name;
  const char* sharing;  ///< makespan's sharing option, "" for the others
};
const Method kMethods[] = {{"zhang-greedy", "zhang-greedy", ""},
                           {"balanced-fruit", "balanced-fruit", ""},
                           {"makespan-regions", "makespan", "region"},
                           {"makespan-fruits", "makespan", "fruit"}};

std::unique_ptr<AllocationMethod> make(const Method& m) {
  Settings s;
  if (*m.sharing) s.push_back({"sharing", m.sharing, {"bench", 0, "sharing"}});
  return allocation_methods().create(m.name, s);
}

AllocationProblem row_instance(std::size_t arms, std::size_t n, std::uint64_t seed) {
  Rng rng(seed, 0);
  std::vector<Fruit> fruits;
  while (fruits.size() < n) {  // uniform in the union of the discs
    const Eigen::Vector2d q(rng.uniform(-0.8, static_cast<double>(arms - 1) + 0.8), rng.uniform(-0.8, 0.8));
    for (std::size_t a = 0; a < arms; ++a)
      if ((q - Eigen::Vector2d(static_cast<double>(a), 0)).norm() <= 0.8) {
        fruits.push_back({std::to_string(fruits.size() + 1), Eigen::Vector3d(q.x(), q.y(), 0.6), 0});
        break;
      }
  }
  RowLayout l;
  l.arms = arms;
  return row_problem(l, fruits, "bench");
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void BM_Allocate(benchmark::State& state) {
  const Method& method = kMethods[state.range(0)];
  const auto arms = static_cast<std::size_t>(state.range(1)), n = static_cast<std::size_t>(state.range(2));
  const auto m = make(method);
  std::uint64_t seed = 1;
  double spread = 0, makespan = 0, proven = 0, time_max = 0;
  for (auto _ : state) {
    const AllocationProblem p = row_instance(arms, n, seed++);
    const auto t0 = std::chrono::steady_clock::now();
    const AllocationResult r = m->allocate(p, Sequencer{});
    time_max = std::max(time_max, seconds_since(t0));
    std::size_t lo = n, hi = 0;
    for (const auto& a : r.arms) lo = std::min(lo, a.order.size()), hi = std::max(hi, a.order.size());
    spread += static_cast<double>(hi - lo);
    makespan += r.makespan;
    proven += r.proven_optimal ? 1 : 0;
    benchmark::DoNotOptimize(r.makespan);
  }
  const double runs = static_cast<double>(state.iterations());
  state.counters["spread"] = spread / runs;
  state.counters["makespan"] = makespan / runs;
  state.counters["proven"] = proven / runs;
  state.counters["time_max_s"] = time_max;
  state.SetLabel(method.label);
}

void allocate_args(benchmark::internal::Benchmark* b) {
  for (int method = 0; method < 4; ++method)
    for (int arms : {2, 3, 4, 6})
      for (int n : {5, 10, 20, 30, 40, 60}) b->Args({method, arms, n});
}
BENCHMARK(BM_Allocate)->Apply(allocate_args)->ArgNames({"method", "arms", "n"})->Iterations(5)->Unit(benchmark::kMillisecond);

void BM_MakespanStudy(benchmark::State& state) {
  const auto arms = static_cast<std::size_t>(state.range(0)), n = static_cast<std::size_t>(state.range(1));
  constexpr int kSeeds = 10;
  Sequencer exact_tours;  // zhang-greedy's allocation with optimal tours
  exact_tours.solver = "bnb";
  double red = 0, red_max = 0, red_x = 0, red_x_max = 0, optimal = 0, optimal_x = 0, proven = 0, proof_max = 0;
  for (auto _ : state) {
    for (int s = 1; s <= kSeeds; ++s) {
      const AllocationProblem p = row_instance(arms, n, static_cast<std::uint64_t>(s));
      const AllocationResult g = allocation_methods().create("zhang-greedy")->allocate(p, Sequencer{});
      const AllocationResult gx = allocation_methods().create("zhang-greedy")->allocate(p, exact_tours);
      const auto t0 = std::chrono::steady_clock::now();
      const AllocationResult r = make(kMethods[3])->allocate(p, Sequencer{});  // per-fruit sharing (the anchor's)
      const double t = seconds_since(t0);
      const double d = (g.makespan - r.makespan) / g.makespan, dx = (gx.makespan - r.makespan) / gx.makespan;
      red += d, red_max = std::max(red_max, d), optimal += d < 1e-9 ? 1 : 0;
      red_x += dx, red_x_max = std::max(red_x_max, dx), optimal_x += dx < 1e-9 ? 1 : 0;
      proven += r.proven_optimal ? 1 : 0;
      if (r.proven_optimal) proof_max = std::max(proof_max, t);
    }
  }
  const double runs = static_cast<double>(kSeeds) * static_cast<double>(state.iterations());
  state.counters["red_mean_pct"] = 100 * red / runs;
  state.counters["red_max_pct"] = 100 * red_max;
  state.counters["greedy_opt"] = optimal / runs;
  state.counters["redx_mean_pct"] = 100 * red_x / runs;
  state.counters["redx_max_pct"] = 100 * red_x_max;
  state.counters["greedyx_opt"] = optimal_x / runs;
  state.counters["proven"] = proven / runs;
  state.counters["proof_max_s"] = proof_max;
}

void study_args(benchmark::internal::Benchmark* b) {
  for (int arms : {2, 3})
    for (int n : {10, 20, 30, 40, 50, 60}) b->Args({arms, n});
}
BENCHMARK(BM_MakespanStudy)->Apply(study_args)->ArgNames({"arms", "n"})->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
