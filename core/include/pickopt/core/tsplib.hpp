#pragma once
// TSPLIB95 instances (.tsp) and tours (.tour). Distances follow TSPLIB exactly (nint rounding, ATT
// pseudo-Euclidean, GEO great circle on the idealised sphere, CEIL_2D), so tour lengths are comparable
// with the published optima in shared/data/tsplib/optima.csv.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "pickopt/core/sequencing.hpp"

namespace pickopt {

struct TsplibInstance {
  std::string name;                 ///< NAME
  std::string type;                 ///< TYPE (TSP, ATSP)
  std::string edge_weight_type;     ///< EUC_2D, CEIL_2D, ATT, GEO, EXPLICIT
  std::size_t dimension = 0;
  std::vector<Eigen::Vector2d> coords;     ///< node coordinates (empty for EXPLICIT without display data)
  std::shared_ptr<const CostModel> cost;   ///< TSPLIB distance function over the nodes
  std::vector<std::string> labels;         ///< "1".."n"
  std::string comment;                     ///< COMMENT lines joined by '\n'
  std::string edge_weight_format;          ///< EDGE_WEIGHT_FORMAT as given (FULL_MATRIX, UPPER_ROW, ...), or empty
};

/// Read a .tsp file. Throws InputError naming file, line and keyword: missing DIMENSION, fewer coordinates
/// than DIMENSION, unknown EDGE_WEIGHT_TYPE / EDGE_WEIGHT_FORMAT, non-numeric fields, duplicate node ids.
TsplibInstance read_tsplib(const std::string& path);
/// Parse .tsp text (`source` names it in errors).
TsplibInstance parse_tsplib(const std::string& text, const std::string& source);
/// The TSPLIB distance function `edge_weight_type` (EUC_2D, CEIL_2D, ATT, GEO) over `coords` as a cost model
/// (kind "tsplib:<type>", cost(i, i) = 0, computed on demand). InputError for any other type.
std::shared_ptr<const CostModel> make_tsplib_cost(const std::string& edge_weight_type, std::vector<Eigen::Vector2d> coords);
/// TSPLIB distance functions (TSPLIB95 documentation, section 2).
double tsplib_euc_2d(const Eigen::Vector2d& a, const Eigen::Vector2d& b);
double tsplib_ceil_2d(const Eigen::Vector2d& a, const Eigen::Vector2d& b);
double tsplib_att(const Eigen::Vector2d& a, const Eigen::Vector2d& b);
double tsplib_geo(const Eigen::Vector2d& a, const Eigen::Vector2d& b);

/// .tour file text for a route given as 0-based node indices (written as 1-based ids, -1 terminated).
std::string format_tsplib_tour(const std::string& name, const std::vector<int>& order, double length);
/// Read a .tour file into 0-based node indices. InputError naming file, line and keyword: missing file,
/// TYPE other than TOUR, missing TOUR_SECTION or -1, non-integer / out-of-range / repeated ids, a node count
/// differing from DIMENSION.
std::vector<int> read_tsplib_tour(const std::string& path);
/// Parse .tour text (`source` names it in errors).
std::vector<int> parse_tsplib_tour(const std::string& text, const std::string& source);

}  // namespace pickopt
