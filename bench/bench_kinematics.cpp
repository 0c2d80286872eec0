// Kinematics speed: forward kinematics, the closed-form IK with all branches (target <= 1 us per pose) and
// the numeric multi-start IK, on random configurations of the shipped arms (fixed seeds, poses precomputed).
// One iteration is one pose, so the Time column is the time per pose.
#include <benchmark/benchmark.h>

#include <exception>
#include <string>
#include <vector>

#include "pickopt/core/ik.hpp"
#include "pickopt/core/rng.hpp"
#include "pickopt/core/robot_io.hpp"

namespace {

using pickopt::JointVector;

const char* const kRobots[] = {"aubo_i5", "rocr6"};

std::vector<JointVector> random_configurations(std::size_t n, std::uint64_t seed) {
  pickopt::Rng rng(seed);
  std::vector<JointVector> qs;
  for (std::size_t k = 0; k < n; ++k) {
    JointVector q(6);
    for (Eigen::Index i = 0; i < 6; ++i) q[i] = rng.uniform(-M_PI, M_PI);
    qs.push_back(q);
  }
  return qs;
}

std::vector<Eigen::Isometry3d> random_poses(const pickopt::RobotModel& robot, std::size_t n, std::uint64_t seed) {
  std::vector<Eigen::Isometry3d> poses;
  for (const JointVector& q : random_configurations(n, seed)) poses.push_back(pickopt::fk(robot, q));
  return poses;
}

void BM_Fk(benchmark::State& state) {
  const pickopt::RobotModel robot = pickopt::load_robot(kRobots[state.range(0)]);
  const auto qs = random_configurations(1024, 1);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(pickopt::fk(robot, qs[k]));
    k = (k + 1) % qs.size();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.SetLabel(robot.name);
}
BENCHMARK(BM_Fk)->Arg(0)->Arg(1);

void BM_IkAnalyticAllBranches(benchmark::State& state) {
  const pickopt::RobotModel robot = pickopt::load_robot(kRobots[state.range(0)]);
  const auto poses = random_poses(robot, 1024, 2);
  pickopt::IkOptions opt;
  opt.within_limits = state.range(1) != 0;
  const pickopt::AnalyticIk solver(robot);  // the chain read once, as a caller solving many poses does
  std::size_t k = 0;
  double branches = 0;
  for (auto _ : state) {
    const pickopt::IkResult res = solver.solve(poses[k], opt);
    branches += static_cast<double>(res.solutions.size());
    benchmark::DoNotOptimize(res.solutions.data());
    k = (k + 1) % poses.size();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["branches_per_pose"] = branches / static_cast<double>(state.iterations());
  state.SetLabel(robot.name + (opt.within_limits ? " within limits" : " all branches"));
}
BENCHMARK(BM_IkAnalyticAllBranches)->Args({0, 0})->Args({1, 0})->Args({0, 1});

void BM_IkNumeric(benchmark::State& state) {
  const pickopt::RobotModel robot = pickopt::load_robot("aubo_i5");
  const auto poses = random_poses(robot, 64, 3);
  pickopt::IkOptions opt;
  opt.restarts = static_cast<int>(state.range(0));
  std::size_t k = 0;
  double branches = 0;
  for (auto _ : state) {
    try {
      const pickopt::IkResult res = pickopt::ik_numeric(robot, poses[k], opt);
      branches += static_cast<double>(res.solutions.size());
      benchmark::DoNotOptimize(res.solutions.data());
    } catch (const std::exception& e) {
      state.SkipWithError((std::string("ik_numeric threw: ") + e.what()).c_str());
      break;
    }
    k = (k + 1) % poses.size();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  if (state.iterations() > 0) state.counters["branches_per_pose"] = branches / static_cast<double>(state.iterations());
  state.SetLabel(std::to_string(opt.restarts) + " restarts");
}
BENCHMARK(BM_IkNumeric)->Arg(16)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
