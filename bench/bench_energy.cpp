// Energy model speed (issue 11): one move's energy with the `dynamics` model on the AUBO-i5 (target <= 30 us per
// move: trajectory synchronisation, Gauss-Legendre points on every phase, KDL recursive Newton-Euler at each point),
// and one inverse-dynamics call. Random moves inside +-pi (fixed seed); one iteration is one move (or one call).
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "pickopt/core/rng.hpp"
#include "pickopt/core/robot_io.hpp"
#include "pickopt/energy/dynamics.hpp"
#include "pickopt/energy/energy_model.hpp"

namespace {

using pickopt::JointVector;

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

// Args: profile (0 trapezoid, 1 S-curve), Gauss-Legendre points per phase.
void BM_MoveEnergyDynamics(benchmark::State& state) {
  const pickopt::RobotModel robot = pickopt::load_robot("aubo_i5");
  pickopt::energy::EnergyOptions options;
  options.quadrature_points = static_cast<int>(state.range(1));
  const pickopt::energy::DynamicsEnergyModel model(robot, options);
  pickopt::energy::MotionOptions motion;
  motion.profile = state.range(0) ? pickopt::energy::MotionProfile::SCurve : pickopt::energy::MotionProfile::Trapezoid;
  const auto qs = random_configurations(1025, 1);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(model.move(qs[k], qs[k + 1], motion).energy_j);
    k = (k + 1) % (qs.size() - 1);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.SetLabel(std::string(state.range(0) ? "S-curve" : "trapezoid") + ", " + std::to_string(state.range(1)) + " points/phase");
}
BENCHMARK(BM_MoveEnergyDynamics)->Args({0, 6})->Args({1, 6})->Args({0, 5})->Args({1, 5})->Unit(benchmark::kMicrosecond);

void BM_MoveEnergyMaProxy(benchmark::State& state) {
  const pickopt::energy::MaProxyEnergyModel model(pickopt::load_robot("aubo_i5"));
  const auto qs = random_configurations(1025, 2);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(model.move(qs[k], qs[k + 1], {}).weighted_rotation_deg);
    k = (k + 1) % (qs.size() - 1);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_MoveEnergyMaProxy)->Unit(benchmark::kMicrosecond);

/// One inverse-dynamics evaluation of the AUBO-i5: range(0) = 0 pickopt's own recursion (the default), 1 KDL's.
void BM_InverseDynamics(benchmark::State& state) {
  pickopt::energy::DynamicsOptions options;
  options.backend = state.range(0) == 0 ? pickopt::energy::RneBackend::Native : pickopt::energy::RneBackend::Kdl;
  state.SetLabel(state.range(0) == 0 ? "native" : "KDL");
  const pickopt::energy::Dynamics dynamics(pickopt::load_robot("aubo_i5"), options);
  const auto qs = random_configurations(1026, 3);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(dynamics.torques(qs[k], qs[k + 1], qs[k + 2]));
    k = (k + 1) % (qs.size() - 2);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_InverseDynamics)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
