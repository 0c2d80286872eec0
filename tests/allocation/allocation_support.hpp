#pragma once
// Fruit sets and rows shared by the allocation tests.
#include <string>
#include <vector>

#include "pickopt/allocation/allocation.hpp"
#include "pickopt/core/rng.hpp"

namespace pickopt::allocation::test_support {

inline std::vector<Fruit> fruits_at(const std::vector<Eigen::Vector2d>& xy, double z = 0.6) {
  std::vector<Fruit> f;
  for (std::size_t i = 0; i < xy.size(); ++i) f.push_back({std::to_string(i + 1), Eigen::Vector3d(xy[i].x(), xy[i].y(), z), 0});
  return f;
}

/// Uniform in the union of the discs (0.8 m around k x 1 m), as Zhang generates them; written out here (not
/// generate_union_fruits) so the tests do not rest on the library's generator.
inline std::vector<Fruit> random_fruits(std::size_t n, std::size_t arms, std::uint64_t seed) {
  Rng rng(seed, 0);
  std::vector<Eigen::Vector2d> xy;
  while (xy.size() < n) {
    const Eigen::Vector2d q(rng.uniform(-0.8, static_cast<double>(arms - 1) + 0.8), rng.uniform(-0.8, 0.8));
    for (std::size_t a = 0; a < arms; ++a)
      if ((q - Eigen::Vector2d(static_cast<double>(a), 0)).norm() <= 0.8) {
        xy.push_back(q);
        break;
      }
  }
  return fruits_at(xy);
}

/// Zhang's row of `arms` arms 1 m apart with 0.8 m disc reach.
inline AllocationProblem row(std::size_t arms, const std::vector<Fruit>& f) {
  RowLayout l;
  l.arms = arms;
  return row_problem(l, f, "fruits.csv");
}

}  // namespace pickopt::allocation::test_support
