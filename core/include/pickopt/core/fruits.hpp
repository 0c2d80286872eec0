#pragma once
// Fruit sets: CSV `id,x,y,z[,mass_g]` in metres with a header, generated sets, and Euclidean cost models.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pickopt/core/sequencing.hpp"

namespace pickopt {

struct Fruit {
  std::string id;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< robot base frame
  double mass_g = 0;                                     ///< 0 when not given
};

/// Read a fruit CSV (header `id,x,y,z[,mass_g]`, metres). InputError with file and line for a missing or
/// wrong header, wrong column count, non-numeric or NaN/Inf values, duplicate ids, negative mass, no rows.
std::vector<Fruit> read_fruits_csv(const std::string& path);
std::vector<Fruit> parse_fruits_csv(const std::string& text, const std::string& source);

/// Plausibility of a fruit set in metres (the file's stated unit): a set whose typical distance from the base is
/// beyond any arm's reach (> 5 m) looks like millimetres; single rows more than 20x as far as the median (and
/// beyond 5 m) look like millimetres among metres. One warning per finding, naming `source` and the rows.
std::vector<std::string> fruit_plausibility_warnings(const std::vector<Fruit>& fruits, const std::string& source);

/// CSV text for `fruits` (header id,x,y,z[,mass_g]; numbers written to round-trip exactly).
std::string format_fruits_csv(const std::vector<Fruit>& fruits, bool with_mass);
/// Positions and ids of a fruit set, in order (for EuclideanCost and make_problem labels).
std::vector<Eigen::Vector3d> fruit_positions(const std::vector<Fruit>& fruits);
std::vector<std::string> fruit_ids(const std::vector<Fruit>& fruits);

/// n fruits uniform (by area) in a horizontal disc of radius_m centred on the base axis at height_m
/// (Zhang et al. 2024 section 4.1: picking plane 0.6 m above the vehicle, disc radius 0.8 m). Ids "1".."n".
std::vector<Fruit> generate_fruits_disc(std::size_t n, double radius_m, double height_m, std::uint64_t seed);

/// n fruits uniform in the horizontal rectangle centred on the base axis, |x| <= depth_m / 2 (along the
/// vehicle's forward axis) and |y| <= width_m / 2, at height_m. Ids "1".."n".
std::vector<Fruit> generate_fruits_rectangle(std::size_t n, double width_m, double depth_m, double height_m, std::uint64_t seed);

/// n fruits in `clusters` bunches (a canopy's fruit is clumped): cluster centres uniform by area in the disc of
/// radius_m at height_m, each fruit assigned round-robin to a centre and offset uniformly inside a ball of
/// cluster_radius_m around it. Ids "1".."n".
std::vector<Fruit> generate_fruits_clusters(std::size_t n, std::size_t clusters, double radius_m, double cluster_radius_m,
                                            double height_m, std::uint64_t seed);

/// n fruits on a trellis wall (fruiting-wall orchards: apples on wires): a vertical plane at x = distance_m in front
/// of the base, `rows` wires at heights height_m + k row_spacing_m (k = 0..rows-1), fruit uniform along y in
/// [-width_m / 2, width_m / 2] on the wire of fruit index mod rows, then jittered uniformly by up to jitter_m in x
/// and z. Use the 3-d metric: in 2-d (x, y) all rows collapse onto one line.
std::vector<Fruit> generate_fruits_trellis(std::size_t n, std::size_t rows, double width_m, double distance_m, double height_m,
                                           double row_spacing_m, double jitter_m, std::uint64_t seed);

/// Euclidean distances in 2-D (x, y: Zhang ignores z) or 3-D, in metres. InputError for `dimensions` other
/// than 2 or 3 or a non-finite point.
class EuclideanCost final : public CostModel {
 public:
  EuclideanCost(std::vector<Eigen::Vector3d> points, int dimensions);
  std::size_t size() const override { return points_.size(); }
  double cost(std::size_t from, std::size_t to) const override;
  std::string kind() const override { return dims_ == 2 ? "euclidean-2d" : "euclidean-3d"; }

 private:
  std::vector<Eigen::Vector3d> points_;
  int dims_;
};

}  // namespace pickopt
