// CSV readers for point pairs and camera rows, and the synthetic pair generator.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "pickopt/calibration/point_pairs.hpp"
#include "pickopt/core/errors.hpp"
#include "pickopt/core/options.hpp"
#include "pickopt/core/text_io.hpp"

namespace pickopt::calibration {
namespace {

bool looks_numeric(const std::string& cell) {
  if (cell.empty()) return false;
  char* end = nullptr;
  std::strtod(cell.c_str(), &end);
  return end != cell.c_str() && *end == '\0';
}

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ",") + n;
  return s;
}

/// A numeric table read against a set of allowed headers (all of the same width).
struct Table {
  std::size_t layout = 0;            ///< which header matched (0 for headerless files)
  bool had_header = false;
  std::vector<std::vector<double>> rows;  ///< in layout column order
  std::vector<int> lines;
  int last_line = 0;
};

Table read_table(const std::string& text, const std::string& source, const std::vector<std::vector<std::string>>& layouts,
                 std::size_t headerless_layout, const std::string& what) {
  const std::size_t width = layouts.front().size();
  std::string allowed_headers;
  for (const auto& l : layouts) allowed_headers += (allowed_headers.empty() ? "" : " or ") + join(l);
  Table t;
  t.layout = headerless_layout;
  std::vector<std::size_t> column_of(width);  // file column -> layout column
  for (std::size_t i = 0; i < width; ++i) column_of[i] = i;
  std::istringstream is(text);
  std::string raw;
  int line_no = 0;
  bool first = true;
  while (std::getline(is, raw)) {
    ++line_no;
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    const std::string line = trim(raw);
    if (line.empty() || line[0] == '#') continue;
    t.last_line = line_no;
    const auto cells = split_trimmed(line, ',');
    if (first) {
      first = false;
      const bool any_numeric = std::any_of(cells.begin(), cells.end(), looks_numeric);
      if (!any_numeric) {  // a header: match it against the allowed layouts (columns in any order)
        t.had_header = true;
        bool matched = false;
        for (std::size_t l = 0; l < layouts.size() && !matched; ++l) {
          if (cells.size() != width) continue;
          std::vector<std::size_t> map(width);
          bool ok = true;
          std::vector<int> seen(width, 0);
          for (std::size_t c = 0; c < width && ok; ++c) {
            const auto it = std::find(layouts[l].begin(), layouts[l].end(), to_lower(cells[c]));
            if (it == layouts[l].end()) ok = false;
            else {
              map[c] = static_cast<std::size_t>(it - layouts[l].begin());
              ok = !seen[map[c]]++;
            }
          }
          if (ok) {
            matched = true;
            t.layout = l;
            column_of = map;
          }
        }
        if (!matched)
          throw InputError({source, line_no, "header"}, line, "unrecognised " + what + " header",
                           allowed_headers + ", or " + std::to_string(width) + " numeric columns without a header");
        continue;
      }
    }
    const auto& names = layouts[t.layout];
    if (cells.size() != width)
      throw InputError({source, line_no, ""}, std::to_string(cells.size()) + " columns",
                       "wrong column count", std::to_string(width) + " comma-separated numbers: " + join(names));
    std::vector<double> row(width);
    for (std::size_t c = 0; c < width; ++c) {
      const std::string& name = names[column_of[c]];
      if (cells[c].empty()) throw InputError({source, line_no, name}, "", "empty cell", "a finite decimal number");
      row[column_of[c]] = parse_finite_double(cells[c], {source, line_no, name});
    }
    t.rows.push_back(std::move(row));
    t.lines.push_back(line_no);
  }
  return t;
}

double rms_spread(const Eigen::Matrix3Xd& p) {
  const Eigen::Vector3d c = p.rowwise().mean();
  return std::sqrt((p.colwise() - c).squaredNorm() / static_cast<double>(p.cols()));
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// A rigid transform keeps distances, so the camera and base point clouds must have the same spread;
// a ratio near 1000 is one column group in mm and the other in m.
// `units` names where the unit is set (e.g. a command-line option) for the hints.
void check_units(PointPairs& p, LengthUnit unit, const InputError::Where& units) {
  const double sc = rms_spread(p.camera), sb = rms_spread(p.base);
  const std::string hint = "the same unit for all six columns, given with " + units.key + " m|mm (convert one group first)";
  if (sc > 0 && sb > 0) {
    const double ratio = sb / sc;
    if (ratio > 100 || ratio < 0.01)
      throw InputError({p.source, 0, ratio > 1 ? "bx,by,bz" : "cx,cy,cz"},
                       fmt::format("base/camera point spacing ratio {:.4g}", ratio),
                       fmt::format("mixed units: the {} columns look like millimetres and the {} columns like metres "
                                   "(a rigid transform keeps distances, so both spreads must match)",
                                   ratio > 1 ? "base (bx,by,bz)" : "camera (cx,cy,cz)",
                                   ratio > 1 ? "camera (cx,cy,cz)" : "base (bx,by,bz)"),
                       hint);
    if (std::abs(ratio - 1) > 0.1)
      p.warnings.push_back(fmt::format("the base points are spread {:.3g}x as wide as the camera points; a rigid "
                                       "transform keeps distances: check the units, scale or gross outliers",
                                       ratio));
  }
  std::vector<double> norms;
  for (Eigen::Index i = 0; i < p.camera.cols(); ++i) norms.push_back(p.camera.col(i).norm());
  const double typical = median(norms);
  if (unit == LengthUnit::Metre && typical > 20)
    throw InputError({p.source, 0, "cx,cy,cz"}, fmt::format("median camera distance {:.4g} m", typical),
                     "the values look like millimetres (a depth camera sees no further than ~20 m)", units.key + " mm");
  if (unit == LengthUnit::Millimetre && typical < 0.01)
    throw InputError({p.source, 0, "cx,cy,cz"}, fmt::format("median camera distance {:.4g} mm", typical * 1000),
                     "the values look like metres (a depth camera sees nothing closer than ~10 mm)", units.key + " m");
}

}  // namespace

LengthUnit parse_length_unit(const std::string& text, const InputError::Where& where) {
  if (text == "m") return LengthUnit::Metre;
  if (text == "mm") return LengthUnit::Millimetre;
  throw InputError(where, text, "unknown length unit", "m, mm");
}

PointPairs PointPairs::subset(const std::vector<int>& mask) const {
  PointPairs out;
  out.source = source;
  const auto n = static_cast<Eigen::Index>(std::count_if(mask.begin(), mask.end(), [](int m) { return m != 0; }));
  out.camera.resize(3, n);
  out.base.resize(3, n);
  Eigen::Index k = 0;
  for (std::size_t i = 0; i < mask.size() && i < size(); ++i) {
    if (!mask[i]) continue;
    out.camera.col(k) = camera.col(static_cast<Eigen::Index>(i));
    out.base.col(k) = base.col(static_cast<Eigen::Index>(i));
    if (i < lines.size()) out.lines.push_back(lines[i]);
    ++k;
  }
  return out;
}

PointPairs PointPairs::without(std::size_t skip) const {
  std::vector<int> mask(size(), 1);
  if (skip < mask.size()) mask[skip] = 0;
  return subset(mask);
}

PointPairs parse_point_pairs(const std::string& csv_text, const std::string& source, LengthUnit unit,
                             const InputError::Where& units_where) {
  const Table t = read_table(csv_text, source, {{"cx", "cy", "cz", "bx", "by", "bz"}}, 0, "point-pair");
  if (t.rows.size() < 3)
    throw InputError({source, t.last_line, ""}, std::to_string(t.rows.size()) + " pairs", "fewer than 3 point pairs",
                     "at least 3 non-collinear pairs (about 20 recommended, Zhang et al. 2024 §3.3)");
  const double scale = unit == LengthUnit::Millimetre ? 1e-3 : 1.0;
  PointPairs p;
  p.source = source;
  p.lines = t.lines;
  const auto n = static_cast<Eigen::Index>(t.rows.size());
  p.camera.resize(3, n);
  p.base.resize(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& r = t.rows[static_cast<std::size_t>(i)];
    p.camera.col(i) = scale * Eigen::Vector3d(r[0], r[1], r[2]);
    p.base.col(i) = scale * Eigen::Vector3d(r[3], r[4], r[5]);
  }
  check_units(p, unit, units_where);
  return p;
}

PointPairs read_point_pairs(const std::string& path, LengthUnit unit, const InputError::Where& units_where) {
  return parse_point_pairs(read_text_file(path, "point-pair file", "a readable CSV file", ""), path, unit, units_where);
}

CameraRows parse_camera_rows(const std::string& csv_text, const std::string& source, LengthUnit unit,
                             CameraRows::Kind headerless) {
  const Table t = read_table(csv_text, source, {{"cx", "cy", "cz"}, {"u", "v", "depth"}},
                             headerless == CameraRows::Kind::CameraPoint ? 0 : 1, "camera-point");
  if (t.rows.empty())
    throw InputError({source, t.last_line, ""}, "0 rows", "no rows to transform", "at least one row of cx,cy,cz or u,v,depth");
  CameraRows out;
  out.kind = t.layout == 0 ? CameraRows::Kind::CameraPoint : CameraRows::Kind::PixelDepth;
  out.source = source;
  out.lines = t.lines;
  const double scale = unit == LengthUnit::Millimetre ? 1e-3 : 1.0;
  out.values.resize(3, static_cast<Eigen::Index>(t.rows.size()));
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const auto& r = t.rows[i];
    const auto c = static_cast<Eigen::Index>(i);
    if (out.kind == CameraRows::Kind::CameraPoint) {
      out.values.col(c) = scale * Eigen::Vector3d(r[0], r[1], r[2]);
    } else {
      if (!(r[2] > 0))
        throw InputError({source, t.lines[i], "depth"}, format_number(r[2]), "depth must be positive (0 means no depth return)",
                         "> 0");
      out.values.col(c) = Eigen::Vector3d(r[0], r[1], scale * r[2]);
    }
  }
  return out;
}

CameraRows read_camera_rows(const std::string& path, LengthUnit unit, CameraRows::Kind headerless) {
  return parse_camera_rows(read_text_file(path, "camera-point file", "a readable CSV file", ""), path, unit, headerless);
}

SyntheticPairs make_synthetic_pairs(const SyntheticPairsSpec& spec, Rng& rng) {
  SyntheticPairs s;
  const auto n = static_cast<Eigen::Index>(spec.pairs);
  s.pairs.camera.resize(3, n);
  s.pairs.base.resize(3, n);
  s.pairs.lines.assign(spec.pairs, 0);
  s.is_outlier.assign(spec.pairs, 0);
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::Vector3d p;
    for (int k = 0; k < 3; ++k) p[k] = rng.uniform(spec.box_min[k], spec.box_max[k]);
    s.pairs.base.col(i) = spec.camera_in_base * p;
    Eigen::Vector3d noise;
    for (int k = 0; k < 3; ++k) noise[k] = spec.noise_sigma_m[k] * rng.normal();
    s.pairs.camera.col(i) = p + noise;
  }
  // Outliers: a random subset (partial Fisher–Yates) displaced by outlier_m in a uniformly random direction.
  std::vector<std::size_t> idx(spec.pairs);
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  const std::size_t k = std::min(spec.outliers, spec.pairs);
  for (std::size_t i = 0; i < k; ++i) {
    const std::size_t j = i + rng.below(static_cast<std::uint32_t>(spec.pairs - i));
    std::swap(idx[i], idx[j]);
    Eigen::Vector3d dir;
    do {
      dir = Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
    } while (dir.norm() < 1e-6);
    s.pairs.base.col(static_cast<Eigen::Index>(idx[i])) += spec.outlier_m * dir.normalized();
    s.is_outlier[idx[i]] = 1;
  }
  return s;
}

}  // namespace pickopt::calibration
