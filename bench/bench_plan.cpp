// Joint-space plans (issue 10): Ma et al. 2023's multiple weighting, its order with exact branches (branch DP), the
// exact plan and joint-space SA on 5 / 10 / 20 / 50 pears (RoCR6, one fixed drop-off, the scenes of the
// ma2023_tables4_6 descriptor), and the cost of one round of Ma's method, i.e. one fruit's 8 x 8 x 8 branch
// combinations. The counter `cost` is each method's weighted joint cost (weight x degrees): compare methods by it.
#include <benchmark/benchmark.h>

#include <memory>

#include "pickopt/core/fruits.hpp"
#include "pickopt/core/robot_io.hpp"
#include "pickopt/energy/energy_model.hpp"
#include "pickopt/energy/joint_weights.hpp"
#include "pickopt/experiments/plan.hpp"
#include "pickopt/solvers/joint_plan.hpp"

namespace {

using namespace pickopt;
constexpr double kDeg = 180.0 / M_PI;

PickScene ma_scene(std::size_t n) {
  PickScene s;
  s.source = "bench";
  s.robot = load_robot("rocr6");
  s.fruits = generate_fruits_trellis(n, 3, 0.5, 0.42, 0.2, 0.1, 0.03, 1);  // ma2023_tables4_6's trellis, seed 1
  s.drop_offs = {{"drop-off", Eigen::Vector3d(0, -0.385, 0.25)}};
  s.initial = JointVector::Zero(6);
  return s;
}

struct Fixture {
  PickScene scene;
  PickCycles cycles;
  std::shared_ptr<const solvers::JointPlanProblem> problem;
  explicit Fixture(std::size_t n) : scene(ma_scene(n)), cycles(build_pick_cycles(scene)) {
    problem = std::make_shared<const solvers::JointPlanProblem>(cycles, scene.initial,
                                                                solvers::weighted_joint_cost(energy::rated_power_weights(scene.robot)));
  }
};

void report(benchmark::State& state, const Fixture& f, double cost_rad) {
  state.counters["cost"] = cost_rad * kDeg;
  state.counters["fruits"] = static_cast<double>(f.cycles.cycles.size());
}

void BM_MultiWeight(benchmark::State& state) {
  const Fixture f(static_cast<std::size_t>(state.range(0)));
  double cost = 0;
  for (auto _ : state) {
    const auto plan = solvers::multi_weight(*f.problem);
    cost = plan.cost;
    benchmark::DoNotOptimize(plan.visits.data());
  }
  report(state, f, cost);
}

void BM_MultiWeightThenBranchDp(benchmark::State& state) {
  const Fixture f(static_cast<std::size_t>(state.range(0)));
  const auto order = solvers::multi_weight(*f.problem).order();
  double cost = 0;
  for (auto _ : state) {
    const auto plan = solvers::branch_dp(*f.problem, order);
    cost = plan.cost;
    benchmark::DoNotOptimize(plan.visits.data());
  }
  report(state, f, cost);
}

void BM_ExactPlan(benchmark::State& state) {
  const Fixture f(static_cast<std::size_t>(state.range(0)));
  solvers::ExactPlanOptions o;
  o.max_n = 20;
  double cost = 0;
  for (auto _ : state) {
    const auto plan = solvers::exact_plan(*f.problem, solvers::Budget{}, o);
    cost = plan.cost;
    benchmark::DoNotOptimize(plan.visits.data());
  }
  report(state, f, cost);
}

void BM_JointSpaceSa(benchmark::State& state) {
  const Fixture f(static_cast<std::size_t>(state.range(0)));
  std::vector<std::string> ids;
  for (const auto& fr : f.scene.fruits) ids.push_back(fr.id);
  const SequencingProblem sp = solvers::joint_plan_sequencing_problem(f.problem, ids);
  std::uint64_t seed = 1;
  double cost = 0;
  for (auto _ : state) {
    const auto r = solvers::run_solver(solvers::SolverRegistry::builtin(), "sa", {}, sp, solvers::Budget{}, seed++);
    cost = r.cost;
    benchmark::DoNotOptimize(r.order.data());
  }
  report(state, f, cost);
}

/// Building the plan problem: every cycle's cost from every arm state over all pre-pick x pick x drop-off branches.
/// Divided by the fruits, one fruit's 8 x 8 x 8 evaluation from every state (Ma's round, for all states at once).
void BM_CycleTable(benchmark::State& state) {
  const PickScene scene = ma_scene(static_cast<std::size_t>(state.range(0)));
  const PickCycles cycles = build_pick_cycles(scene);
  const auto cost = solvers::weighted_joint_cost(energy::rated_power_weights(scene.robot));
  for (auto _ : state) {
    solvers::JointPlanProblem p(cycles, scene.initial, cost);
    benchmark::DoNotOptimize(p.states());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(cycles.cycles.size()));
}

/// The energy objective's cost tables (issue 11: <= 2 s for 200 fruits on 2 cores): every cycle from every arm state,
/// each move priced by the dynamics model, on range(1) threads with one model each; range(2) = 1: continuous picking
/// (no drop-off: every fruit-to-fruit pair of branches). The plan's trapezoid profile, the pick segment at V1 / 10.
void BM_EnergyTable(benchmark::State& state) {
  PickScene scene = ma_scene(static_cast<std::size_t>(state.range(0)));
  if (state.range(2) == 1) scene.drop_offs.clear();
  const PickCycles cycles = build_pick_cycles(scene);
  const energy::MotionOptions approach;
  const energy::MotionOptions pick = energy::pick_segment_options(approach, 10);
  auto factory = [&] {
    auto model = std::make_shared<const energy::DynamicsEnergyModel>(scene.robot);
    return solvers::SegmentCost([model, approach, pick](const JointVector& a, const JointVector& b, solvers::Segment k) {
      return model->move(a, b, k == solvers::Segment::Pick ? pick : approach).energy_j;
    });
  };
  for (auto _ : state) {
    solvers::JointPlanProblem p(cycles, scene.initial, factory, static_cast<int>(state.range(1)));
    benchmark::DoNotOptimize(p.states());
  }
  state.counters["fruits"] = static_cast<double>(cycles.cycles.size());
}

/// A whole `plan --objective energy` (IK, the energy tables on one thread, the method, the totals) with sa or ls
/// (range(1): 0 sa, 1 ls) on range(0) fruits, seed 1, 20000 evaluations. Counter energy_wh: the plan's energy.
void BM_EnergyPlan(benchmark::State& state) {
  const PickScene scene = ma_scene(static_cast<std::size_t>(state.range(0)));
  experiments::PlanRequest q;
  q.method = state.range(1) == 0 ? "sa" : "ls";
  q.objective = "energy";
  q.threads = 1;
  q.budget.max_evaluations = 20000;
  state.SetLabel(q.method);
  double wh = 0;
  for (auto _ : state) wh = experiments::plan_picking(scene, q).totals.energy_wh;
  state.counters["energy_wh"] = wh;
}

/// IK for every waypoint of every fruit (the scene's cycles).
void BM_BuildCycles(benchmark::State& state) {
  const PickScene scene = ma_scene(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    const auto c = build_pick_cycles(scene);
    benchmark::DoNotOptimize(c.cycles.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * state.range(0));
}

BENCHMARK(BM_MultiWeight)->Arg(5)->Arg(10)->Arg(20)->Arg(50)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MultiWeightThenBranchDp)->Arg(5)->Arg(10)->Arg(20)->Arg(50)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ExactPlan)->Arg(5)->Arg(10)->Arg(16)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_JointSpaceSa)->Arg(5)->Arg(10)->Arg(20)->Arg(50)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CycleTable)->Arg(20)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EnergyTable)->Args({200, 1, 0})->Args({200, 2, 0})->Args({200, 1, 1})->Args({200, 2, 1})->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EnergyPlan)->Args({20, 0})->Args({20, 1})->Args({50, 0})->Args({50, 1})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BuildCycles)->Arg(20)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
