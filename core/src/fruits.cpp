// Fruit sets: CSV reader/writer, the generated picking disc of Zhang et al. 2024 (section 4.1), Euclidean costs.
#include "pickopt/core/fruits.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <sstream>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/rng.hpp"
#include "pickopt/core/text_io.hpp"

namespace pickopt {
namespace {

const char* const kHeaderAllowed = "header id,x,y,z or id,x,y,z,mass_g";

std::string shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace

std::vector<Fruit> parse_fruits_csv(const std::string& text_in, const std::string& source) {
  const auto lines = split_lines(std::string(strip_bom(text_in)));
  const std::vector<std::string> names = {"id", "x", "y", "z", "mass_g"};

  std::size_t i = 0;
  while (i < lines.size() && trim(lines[i]).empty()) ++i;
  if (i == lines.size()) throw InputError({source, 1, "header"}, "", "empty file", kHeaderAllowed);

  const int header_line = static_cast<int>(i) + 1;
  const auto header = split_trimmed(lines[i], ',');
  if (header.size() != 4 && header.size() != 5)
    throw InputError({source, header_line, "header"}, trim(lines[i]),
                     "wrong header: " + std::to_string(header.size()) + " columns", kHeaderAllowed);
  for (std::size_t c = 0; c < header.size(); ++c)
    if (to_lower(header[c]) != names[c])
      throw InputError({source, header_line, "header"}, header[c],
                       "wrong header: column " + std::to_string(c + 1) + " must be '" + names[c] + "'", kHeaderAllowed);
  const bool with_mass = header.size() == 5;

  std::vector<Fruit> fruits;
  std::map<std::string, int> id_line;
  for (++i; i < lines.size(); ++i) {
    if (trim(lines[i]).empty()) continue;
    const int line = static_cast<int>(i) + 1;
    const auto f = split_trimmed(lines[i], ',');
    if (f.size() != header.size())
      throw InputError({source, line, "columns"}, std::to_string(f.size()) + " columns",
                       "wrong column count", std::to_string(header.size()) + " columns as in the header");
    Fruit fruit;
    fruit.id = f[0];
    if (fruit.id.empty()) throw InputError({source, line, "id"}, "", "empty id", "a non-empty id");
    const auto [it, inserted] = id_line.emplace(fruit.id, line);
    if (!inserted)
      throw InputError({source, line, "id"}, fruit.id, "duplicate id (first on line " + std::to_string(it->second) + ")",
                       "unique ids");
    for (int c = 0; c < 3; ++c)
      fruit.position_m[c] = parse_finite_double(f[static_cast<std::size_t>(c) + 1], {source, line, names[static_cast<std::size_t>(c) + 1]});
    if (with_mass) {
      fruit.mass_g = parse_finite_double(f[4], {source, line, "mass_g"});
      if (fruit.mass_g < 0) throw InputError({source, line, "mass_g"}, f[4], "negative mass", ">= 0 grams");
    }
    fruits.push_back(std::move(fruit));
  }
  if (fruits.empty())
    throw InputError({source, static_cast<int>(lines.size()), "rows"}, "", "no data rows after the header",
                     "one row id,x,y,z" + std::string(with_mass ? ",mass_g" : "") + " per fruit");
  return fruits;
}

std::vector<std::string> fruit_plausibility_warnings(const std::vector<Fruit>& fruits, const std::string& source) {
  constexpr double kReach_m = 5.0;       // no picking arm reaches further; mm coordinates of a 1 m arm are ~1000
  constexpr double kOutlierFactor = 20;  // a row in mm among metres is ~1000x further than the others
  std::vector<std::string> out;
  if (fruits.empty()) return out;
  std::vector<double> dist;
  for (const auto& f : fruits) dist.push_back(f.position_m.norm());
  std::vector<double> sorted = dist;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const double median = sorted[sorted.size() / 2];
  if (median > kReach_m) {
    out.push_back(fmt::format("{}: the fruits lie {:.4g} m from the base (median); the file must be in metres and "
                              "these values look like millimetres (divide by 1000)", printable(source), median));
    return out;
  }
  std::string rows;
  int count = 0;
  for (std::size_t i = 0; i < fruits.size(); ++i)
    if (dist[i] > kReach_m && dist[i] > kOutlierFactor * std::max(median, 1e-3)) {
      if (count < 5) rows += fmt::format("{}id {} ({:.4g} m)", count ? ", " : "", printable(fruits[i].id, 40), dist[i]);
      ++count;
    }
  if (count)
    out.push_back(fmt::format("{}: {} fruit{} far beyond the others (median {:.3g} m): {}{}; millimetres among "
                              "metres?", printable(source), count, count > 1 ? "s lie" : " lies", median, rows,
                              count > 5 ? ", ..." : ""));
  return out;
}

std::vector<Fruit> read_fruits_csv(const std::string& path) {
  return parse_fruits_csv(read_text_file(path, "fruit CSV file", "a readable CSV file"), path);
}

std::string format_fruits_csv(const std::vector<Fruit>& fruits, bool with_mass) {
  std::ostringstream os;
  os << (with_mass ? "id,x,y,z,mass_g\n" : "id,x,y,z\n");
  for (const auto& f : fruits) {
    os << f.id << ',' << shortest(f.position_m.x()) << ',' << shortest(f.position_m.y()) << ',' << shortest(f.position_m.z());
    if (with_mass) os << ',' << shortest(f.mass_g);
    os << '\n';
  }
  return os.str();
}

std::vector<Eigen::Vector3d> fruit_positions(const std::vector<Fruit>& fruits) {
  std::vector<Eigen::Vector3d> p;
  p.reserve(fruits.size());
  for (const auto& f : fruits) p.push_back(f.position_m);
  return p;
}

std::vector<std::string> fruit_ids(const std::vector<Fruit>& fruits) {
  std::vector<std::string> ids;
  ids.reserve(fruits.size());
  for (const auto& f : fruits) ids.push_back(f.id);
  return ids;
}

std::vector<Fruit> generate_fruits_disc(std::size_t n, double radius_m, double height_m, std::uint64_t seed) {
  if (!std::isfinite(radius_m) || radius_m <= 0)
    throw InputError({"option", 0, "radius_m"}, std::to_string(radius_m), "disc radius must be positive", "> 0 m");
  if (!std::isfinite(height_m)) throw InputError({"option", 0, "height_m"}, std::to_string(height_m), "height must be finite", "a finite height in m");
  check_problem_size(n, {"option", 0, "fruits"});  // before allocating n fruits
  Rng rng(seed);
  std::vector<Fruit> fruits(n);
  for (std::size_t k = 0; k < n; ++k) {
    // Uniform by area: r = R sqrt(u), phi = 2 pi u' (inverse CDF of the radial density 2r/R^2).
    const double u = rng.uniform();
    const double u2 = rng.uniform();
    const double r = radius_m * std::sqrt(u);
    const double phi = 2.0 * M_PI * u2;
    fruits[k].id = std::to_string(k + 1);
    fruits[k].position_m = Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), height_m);
  }
  return fruits;
}

namespace {
void check_positive(double v, const char* key, const char* what) {
  if (!std::isfinite(v) || v <= 0) throw InputError({"option", 0, key}, std::to_string(v), std::string(what) + " must be positive", "> 0 m");
}
void check_finite(double v, const char* key) {
  if (!std::isfinite(v)) throw InputError({"option", 0, key}, std::to_string(v), "must be finite", "a finite length in m");
}
std::vector<Fruit> numbered(std::size_t n) {
  check_problem_size(n, {"option", 0, "fruits"});  // before allocating n fruits
  std::vector<Fruit> fruits(n);
  for (std::size_t k = 0; k < n; ++k) fruits[k].id = std::to_string(k + 1);
  return fruits;
}
}  // namespace

std::vector<Fruit> generate_fruits_rectangle(std::size_t n, double width_m, double depth_m, double height_m, std::uint64_t seed) {
  check_positive(width_m, "width_m", "rectangle width");
  check_positive(depth_m, "depth_m", "rectangle depth");
  check_finite(height_m, "height_m");
  std::vector<Fruit> fruits = numbered(n);
  Rng rng(seed);
  for (auto& f : fruits) {
    const double x = rng.uniform(-0.5 * depth_m, 0.5 * depth_m);
    const double y = rng.uniform(-0.5 * width_m, 0.5 * width_m);
    f.position_m = Eigen::Vector3d(x, y, height_m);
  }
  return fruits;
}

std::vector<Fruit> generate_fruits_clusters(std::size_t n, std::size_t clusters, double radius_m, double cluster_radius_m,
                                            double height_m, std::uint64_t seed) {
  if (clusters == 0) throw InputError({"option", 0, "clusters"}, "0", "at least one cluster is needed", ">= 1");
  check_positive(radius_m, "radius_m", "disc radius");
  check_positive(cluster_radius_m, "cluster_radius_m", "cluster radius");
  check_finite(height_m, "height_m");
  std::vector<Fruit> fruits = numbered(n);
  Rng rng(seed);
  std::vector<Eigen::Vector3d> centres(std::min(clusters, std::max<std::size_t>(n, 1)));
  for (auto& c : centres) {  // uniform by area, as generate_fruits_disc
    const double r = radius_m * std::sqrt(rng.uniform());
    const double phi = 2.0 * M_PI * rng.uniform();
    c = Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), height_m);
  }
  for (std::size_t k = 0; k < n; ++k) {
    Eigen::Vector3d d;
    do {  // uniform in the unit ball by rejection from the cube (acceptance pi/6)
      d = Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    } while (d.squaredNorm() > 1.0);
    fruits[k].position_m = centres[k % centres.size()] + cluster_radius_m * d;
  }
  return fruits;
}

std::vector<Fruit> generate_fruits_trellis(std::size_t n, std::size_t rows, double width_m, double distance_m, double height_m,
                                           double row_spacing_m, double jitter_m, std::uint64_t seed) {
  if (rows == 0) throw InputError({"option", 0, "rows"}, "0", "at least one row is needed", ">= 1");
  check_positive(width_m, "width_m", "trellis width");
  check_positive(distance_m, "distance_m", "trellis distance");
  check_positive(row_spacing_m, "row_spacing_m", "row spacing");
  check_finite(height_m, "height_m");
  if (!std::isfinite(jitter_m) || jitter_m < 0) throw InputError({"option", 0, "jitter_m"}, std::to_string(jitter_m), "jitter must not be negative", ">= 0 m");
  std::vector<Fruit> fruits = numbered(n);
  Rng rng(seed);
  for (std::size_t k = 0; k < n; ++k) {
    const double y = rng.uniform(-0.5 * width_m, 0.5 * width_m);
    const double dx = rng.uniform(-jitter_m, jitter_m);
    const double dz = rng.uniform(-jitter_m, jitter_m);
    const double z = height_m + static_cast<double>(k % rows) * row_spacing_m;
    fruits[k].position_m = Eigen::Vector3d(distance_m + dx, y, z + dz);
  }
  return fruits;
}

EuclideanCost::EuclideanCost(std::vector<Eigen::Vector3d> points, int dimensions) : points_(std::move(points)), dims_(dimensions) {
  if (dims_ != 2 && dims_ != 3)
    throw InputError({"option", 0, "dimensions"}, std::to_string(dims_), "Euclidean cost dimension not supported", "2 or 3");
  for (std::size_t k = 0; k < points_.size(); ++k)
    if (!points_[k].allFinite())
      throw InputError({"option", 0, "points"}, "point " + std::to_string(k + 1), "non-finite coordinate", "finite x, y, z");
}

double EuclideanCost::cost(std::size_t from, std::size_t to) const {
  const Eigen::Vector3d d = points_[from] - points_[to];
  return dims_ == 2 ? std::sqrt(d.x() * d.x() + d.y() * d.y()) : d.norm();
}

}  // namespace pickopt
