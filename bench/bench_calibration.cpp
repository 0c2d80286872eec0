// Point-pair eye-to-hand calibration (issue #4): 20 pairs, 2 mm noise, 2 outliers of 50 mm, 1000 trials with fixed
// seeds. Per method: median rotation error and error at the workspace centroid (over the 1000 trials, as
// counters and in the table printed at the end), and the runtime of one calibration without leave-one-out.
// Targets: closed form <= 20 us, Ceres robust <= 2 ms, robust methods >= 4x more accurate in rotation than affine-ls.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <vector>

#include "pickopt/calibration/point_calibration.hpp"
#include "pickopt/core/rng.hpp"

namespace {

using namespace pickopt;
using namespace pickopt::calibration;

constexpr int kTrials = 1000;

Eigen::Isometry3d truth() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(2.3, Eigen::Vector3d(0.3, -0.8, 0.5).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.45, -0.2, 0.9);
  return T;
}

const std::vector<PointPairs>& data_sets() {
  static const std::vector<PointPairs> sets = [] {
    std::vector<PointPairs> v;
    SyntheticPairsSpec spec;
    spec.camera_in_base = truth();
    spec.pairs = 20;
    spec.noise_sigma_m = Eigen::Vector3d::Constant(0.002);
    spec.outliers = 2;
    spec.outlier_m = 0.05;
    for (int k = 0; k < kTrials; ++k) {
      Rng rng(2024, static_cast<std::uint64_t>(k));
      v.push_back(make_synthetic_pairs(spec, rng).pairs);
    }
    return v;
  }();
  return sets;
}

struct Config {
  std::string label;
  CalibrationRequest request;
};

Setting set(const std::string& k, const std::string& v) { return {k, v, {"bench", 0, k}}; }

// Robust-loss scales of 3 mm: about the norm of a clean residual (2 mm per axis x sqrt(3)); see the README.
std::vector<Config> configs() {
  auto req = [](std::string method, Settings s = {}, double ransac = 0, double trim = 0) {
    CalibrationRequest q;
    q.method = std::move(method);
    q.settings = std::move(s);
    q.outliers.ransac_threshold_m = ransac;
    q.outliers.trim_k = trim;
    q.leave_one_out = false;
    return q;
  };
  return {
      {"affine-ls", req("affine-ls")},
      {"rigid-svd", req("rigid-svd")},
      {"ceres", req("ceres")},
      {"ceres/huber:0.003", req("ceres", {set("loss", "huber"), set("loss_scale_m", "0.003")})},
      {"ceres/cauchy:0.003", req("ceres", {set("loss", "cauchy"), set("loss_scale_m", "0.003")})},
      {"ceres/soft-l1:0.003", req("ceres", {set("loss", "soft-l1"), set("loss_scale_m", "0.003")})},
      {"ceres/cauchy:0.003/no-cov",
       req("ceres", {set("loss", "cauchy"), set("loss_scale_m", "0.003"), set("covariance", "false")})},
      {"ipopt", req("ipopt")},
      {"nlopt/slsqp", req("nlopt")},
      {"nlopt/auglag-lbfgs", req("nlopt", {set("algorithm", "auglag-lbfgs")})},
      {"affine-ls+ransac:0.01", req("affine-ls", {}, 0.01)},
      {"rigid-svd+ransac:0.01", req("rigid-svd", {}, 0.01)},
      {"ceres+ransac:0.01", req("ceres", {}, 0.01)},
      {"rigid-svd+trim:3", req("rigid-svd", {}, 0, 3.0)},
  };
}

struct Accuracy {
  double median_rot_deg = 0, median_centroid_mm = 0, mean_runtime_us = 0;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

Accuracy accuracy(const CalibrationRequest& q) {
  std::vector<double> rot, cen;
  double total_s = 0;
  for (const auto& pairs : data_sets()) {
    const auto t0 = std::chrono::steady_clock::now();
    const PointCalibration r = calibrate_points(pairs, q);
    total_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rot.push_back(rotation_distance(r.rotation, truth().linear()) * 180 / M_PI);
    const Eigen::Vector3d c = pairs.camera.rowwise().mean();
    cen.push_back(1e3 * ((r.R * c + r.t) - truth() * c).norm());
  }
  return {median(rot), median(cen), 1e6 * total_s / kTrials};
}

std::map<std::string, Accuracy>& accuracy_table() {
  static std::map<std::string, Accuracy> table;
  return table;
}

void run(benchmark::State& state, const Config& config) {
  const auto& sets = data_sets();
  std::size_t k = 0;
  for (auto _ : state) {
    PointCalibration r = calibrate_points(sets[k++ % sets.size()], config.request);
    benchmark::DoNotOptimize(r.t);
  }
  auto& table = accuracy_table();
  if (!table.count(config.label)) table[config.label] = accuracy(config.request);
  const Accuracy& a = table[config.label];
  state.counters["median_rot_deg"] = a.median_rot_deg;
  state.counters["median_centroid_mm"] = a.median_centroid_mm;
}

}  // namespace

int main(int argc, char** argv) {
  for (const auto& c : configs())
    benchmark::RegisterBenchmark(("calibrate/" + c.label).c_str(), [c](benchmark::State& s) { run(s, c); })
        ->Unit(benchmark::kMicrosecond);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();

  auto& table = accuracy_table();
  if (table.empty()) return 0;
  const double affine_rot = table.count("affine-ls") ? table["affine-ls"].median_rot_deg : NAN;
  fmt::print("\n{} trials: 20 pairs, 2 mm noise, 2 outliers of 50 mm\n", kTrials);
  fmt::print("{:<28} {:>16} {:>20} {:>20} {:>16}\n", "method", "median rot (deg)", "median centroid (mm)",
             "affine-ls rot / this", "mean time (us)");
  for (const auto& c : configs()) {
    if (!table.count(c.label)) continue;
    const Accuracy& a = table[c.label];
    fmt::print("{:<28} {:>16.4f} {:>20.3f} {:>20.2f} {:>16.1f}\n", c.label, a.median_rot_deg, a.median_centroid_mm,
               affine_rot / a.median_rot_deg, a.mean_runtime_us);
  }
  return 0;
}
