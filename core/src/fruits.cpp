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
