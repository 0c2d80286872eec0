// TSPLIB95 readers and distance functions (Reinelt, "TSPLIB 95", Universitaet Heidelberg 1995, sections 1-2).
#include "pickopt/core/tsplib.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/text_io.hpp"

namespace pickopt {
namespace {

// ---------------------------------------------------------------- distances (TSPLIB95 section 2)

enum class Metric { Euc2d, Ceil2d, Att, Geo };

const char* const kSupportedTypes = "EUC_2D, CEIL_2D, ATT, GEO, EXPLICIT";

bool metric_of(const std::string& type, Metric& out) {
  if (type == "EUC_2D") out = Metric::Euc2d;
  else if (type == "CEIL_2D") out = Metric::Ceil2d;
  else if (type == "ATT") out = Metric::Att;
  else if (type == "GEO") out = Metric::Geo;
  else return false;
  return true;
}

// nint(x) = (int)(x + 0.5) for the non-negative values used here; floor avoids int overflow.
double nint(double x) { return std::floor(x + 0.5); }

// TSPLIB95 2.4: PI = 3.141593 (sic), deg = (int) x, min = x - deg, rad = PI * (deg + 5 * min / 3) / 180.
double geo_radians(double x) {
  constexpr double kPi = 3.141593;
  const double deg = std::trunc(x);
  const double min = x - deg;
  return kPi * (deg + 5.0 * min / 3.0) / 180.0;
}

// TSPLIB95 2.4: RRR = 6378.388, dij = (int)(RRR * acos(0.5((1+q1)q2 - (1-q1)q3)) + 1.0), x = latitude.
double geo_from_radians(double lat_i, double lon_i, double lat_j, double lon_j) {
  constexpr double kRrr = 6378.388;
  const double q1 = std::cos(lon_i - lon_j);
  const double q2 = std::cos(lat_i - lat_j);
  const double q3 = std::cos(lat_i + lat_j);
  // Clamp only guards acos against rounding just outside [-1, 1] (coincident points); TSPLIB values unchanged.
  const double arg = std::clamp(0.5 * ((1.0 + q1) * q2 - (1.0 - q1) * q3), -1.0, 1.0);
  return std::floor(kRrr * std::acos(arg) + 1.0);
}

class TsplibCoordCost final : public CostModel {
 public:
  TsplibCoordCost(Metric metric, std::string type, std::vector<Eigen::Vector2d> coords)
      : metric_(metric), type_(std::move(type)), coords_(std::move(coords)) {
    if (metric_ == Metric::Geo) {
      geo_.reserve(coords_.size());
      for (const auto& c : coords_) geo_.emplace_back(geo_radians(c.x()), geo_radians(c.y()));
    }
  }
  std::size_t size() const override { return coords_.size(); }
  double cost(std::size_t from, std::size_t to) const override {
    if (from == to) return 0.0;
    switch (metric_) {
      case Metric::Euc2d: return tsplib_euc_2d(coords_[from], coords_[to]);
      case Metric::Ceil2d: return tsplib_ceil_2d(coords_[from], coords_[to]);
      case Metric::Att: return tsplib_att(coords_[from], coords_[to]);
      case Metric::Geo: return geo_from_radians(geo_[from].x(), geo_[from].y(), geo_[to].x(), geo_[to].y());
    }
    return 0.0;
  }
  std::string kind() const override { return "tsplib:" + type_; }

 private:
  Metric metric_;
  std::string type_;
  std::vector<Eigen::Vector2d> coords_;
  std::vector<Eigen::Vector2d> geo_;  ///< (latitude, longitude) in radians, for GEO
};

// ---------------------------------------------------------------- text helpers

std::vector<std::string> split_ws(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream is(s);
  std::string tok;
  while (is >> tok) out.push_back(tok);
  return out;
}

bool parse_number(const std::string& tok, double& out) {
  const char* b = tok.data();
  const char* e = tok.data() + tok.size();
  if (b != e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e && std::isfinite(out);
}

bool parse_integer(const std::string& tok, long long& out) {
  const char* b = tok.data();
  const char* e = tok.data() + tok.size();
  if (b != e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e;
}

bool starts_like_number(const std::string& tok) {
  const unsigned char c = static_cast<unsigned char>(tok[0]);
  return std::isdigit(c) || c == '-' || c == '+' || c == '.';
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

/// A line split into its keyword and (after the first ':') value.
struct KeyLine {
  std::string key;    ///< upper-cased keyword
  std::string value;  ///< trimmed text after ':'
  bool has_colon = false;
};

KeyLine split_key(const std::string& trimmed) {
  KeyLine k;
  std::size_t i = 0;
  while (i < trimmed.size() && trimmed[i] != ':' && !std::isspace(static_cast<unsigned char>(trimmed[i]))) ++i;
  k.key = to_upper(trimmed.substr(0, i));
  const std::size_t colon = trimmed.find(':', i);
  const std::string between = trim(trimmed.substr(i, colon == std::string::npos ? std::string::npos : colon - i));
  if (colon != std::string::npos && between.empty()) {
    k.has_colon = true;
    k.value = trim(trimmed.substr(colon + 1));
  } else {
    k.value = trim(trimmed.substr(i));
  }
  return k;
}

// ---------------------------------------------------------------- .tsp parser

const std::vector<std::string> kHeaderKeys = {"NAME",           "TYPE",           "COMMENT",         "DIMENSION",
                                              "EDGE_WEIGHT_TYPE", "EDGE_WEIGHT_FORMAT", "NODE_COORD_TYPE",
                                              "DISPLAY_DATA_TYPE"};
const std::vector<std::string> kSections = {"NODE_COORD_SECTION", "EDGE_WEIGHT_SECTION", "DISPLAY_DATA_SECTION"};
const std::vector<std::string> kFormats = {"FUNCTION",       "FULL_MATRIX",    "UPPER_ROW",      "LOWER_ROW",
                                           "UPPER_DIAG_ROW", "LOWER_DIAG_ROW", "UPPER_COL",      "LOWER_COL",
                                           "UPPER_DIAG_COL", "LOWER_DIAG_COL"};
constexpr long long kMaxDimension = 10'000'000;
constexpr double kMaxCoordinate = 1e15;  // doubles hold integers exactly to 2^53 ~ 9e15: distances stay exact
constexpr long long kMaxExplicitDimension = 20'000;  // an explicit matrix beyond this does not fit in memory

bool contains(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }

/// Iterates the (row, column) cells of a TSPLIB matrix format in file order (TSPLIB95 section 1.2).
/// A column-wise triangle of a symmetric matrix lists the same numbers as the opposite row-wise one.
class MatrixCursor {
 public:
  MatrixCursor(const std::string& format, std::size_t n) : n_(n) {
    std::string f = format;
    if (f == "UPPER_COL") f = "LOWER_ROW";
    else if (f == "LOWER_COL") f = "UPPER_ROW";
    else if (f == "UPPER_DIAG_COL") f = "LOWER_DIAG_ROW";
    else if (f == "LOWER_DIAG_COL") f = "UPPER_DIAG_ROW";
    full_ = f == "FULL_MATRIX";
    upper_ = f == "UPPER_ROW" || f == "UPPER_DIAG_ROW";
    diag_ = f == "UPPER_DIAG_ROW" || f == "LOWER_DIAG_ROW";
    if (full_) total_ = n * n;
    else total_ = diag_ ? n * (n + 1) / 2 : n * (n - 1) / 2;
    start();
  }
  std::size_t total() const { return total_; }
  std::size_t row() const { return i_; }
  std::size_t col() const { return j_; }
  bool symmetric_fill() const { return !full_; }
  void advance() {
    ++j_;
    if (j_ >= end_col(i_)) {
      ++i_;
      while (i_ < n_ && first_col(i_) >= end_col(i_)) ++i_;  // empty rows (first/last row without diagonal)
      j_ = i_ < n_ ? first_col(i_) : 0;
    }
  }
  void start() {
    i_ = 0;
    while (i_ < n_ && first_col(i_) >= end_col(i_)) ++i_;
    j_ = i_ < n_ ? first_col(i_) : 0;
  }

 private:
  std::size_t first_col(std::size_t i) const {
    if (full_) return 0;
    if (upper_) return diag_ ? i : i + 1;
    return 0;
  }
  std::size_t end_col(std::size_t i) const {
    if (full_ || upper_) return n_;
    return diag_ ? i + 1 : i;
  }
  std::size_t n_;
  bool full_ = false, upper_ = false, diag_ = false;
  std::size_t total_ = 0;
  std::size_t i_ = 0, j_ = 0;
};

class TspParser {
 public:
  TspParser(const std::string& text, std::string source) : source_(std::move(source)), lines_(split_lines(text)) {}

  TsplibInstance run() {
    bool any = false;
    for (const auto& l : lines_)
      if (!trim(l).empty()) any = true;
    if (!any)
      throw InputError({source_, 1, ""}, "", "empty file",
                       "a TSPLIB .tsp file: NAME, TYPE, DIMENSION, EDGE_WEIGHT_TYPE, then NODE_COORD_SECTION or EDGE_WEIGHT_SECTION");

    std::size_t i = 0;
    while (i < lines_.size()) {
      const std::string t = trim(lines_[i]);
      const int line = static_cast<int>(i) + 1;
      if (t.empty()) {
        ++i;
        continue;
      }
      const KeyLine k = split_key(t);
      if (k.key.empty()) throw InputError({source_, line, ""}, t, "line without a keyword", "KEY : value");
      if (k.key == "EOF") break;
      if (starts_like_number(k.key))
        throw InputError({source_, line, last_section_}, t,
                         "number outside a data section (more entries than DIMENSION = " + std::to_string(n_) +
                             " and the format declare?)",
                         "keywords " + join(kHeaderKeys) + ", sections " + join(kSections) + ", EOF");
      if (contains(kSections, k.key)) {
        if (!k.value.empty())
          throw InputError({source_, line, k.key}, k.value, "text after a section keyword", "the data on the following lines");
        if (section_line_.count(k.key))
          throw InputError({source_, line, k.key}, k.key,
                           "section repeated (first on line " + std::to_string(section_line_[k.key]) + ")", "each section once");
        section_line_[k.key] = line;
        last_section_ = k.key;
        i = section(k.key, i);
        continue;
      }
      header(k, t, line);
      ++i;
    }
    return finish();
  }

 private:
  InputError::Where at(int line, const std::string& key) const { return {source_, line, key}; }
  int last_line() const { return std::max(1, static_cast<int>(lines_.size())); }

  void header(const KeyLine& k, const std::string& t, int line) {
    if (!contains(kHeaderKeys, k.key)) {
      const bool other_section = k.key.size() > 8 && k.key.compare(k.key.size() - 8, 8, "_SECTION") == 0;
      throw InputError(at(line, k.key), k.key, other_section ? "unsupported section" : "unknown keyword",
                       other_section ? join(kSections) : join(kHeaderKeys) + ", " + join(kSections) + ", EOF");
    }
    if (!k.has_colon)
      throw InputError(at(line, k.key), t, "expected `" + k.key + " : value`", "KEY : value or KEY: value");
    if (k.key == "COMMENT") {
      comment_ += (comment_.empty() ? "" : "\n") + k.value;
      return;
    }
    if (key_line_.count(k.key))
      throw InputError(at(line, k.key), k.value, "keyword repeated (first on line " + std::to_string(key_line_[k.key]) + ")",
                       "each keyword once");
    key_line_[k.key] = line;
    const std::string v = to_upper(k.value);
    if (k.key == "NAME") {
      name_ = k.value;
    } else if (k.key == "TYPE") {
      if (v != "TSP" && v != "ATSP") throw InputError(at(line, k.key), k.value, "unsupported problem TYPE", "TSP, ATSP");
      type_ = v;
    } else if (k.key == "DIMENSION") {
      long long d = 0;
      if (!parse_integer(k.value, d) || d < 1 || d > kMaxDimension)
        throw InputError(at(line, k.key), k.value, "DIMENSION must be a positive integer",
                         "1.." + std::to_string(kMaxDimension));
      n_ = static_cast<std::size_t>(d);
      check_problem_size(n_, at(line, k.key));  // refuse what the dense matrix cannot hold, before reading on
    } else if (k.key == "EDGE_WEIGHT_TYPE") {
      Metric m{};
      if (v != "EXPLICIT" && !metric_of(v, m))
        throw InputError(at(line, k.key), k.value, "unknown or unsupported EDGE_WEIGHT_TYPE", kSupportedTypes);
      weight_type_ = v;
    } else if (k.key == "EDGE_WEIGHT_FORMAT") {
      if (!contains(kFormats, v)) throw InputError(at(line, k.key), k.value, "unknown EDGE_WEIGHT_FORMAT", join(kFormats));
      format_ = v;
    } else if (k.key == "NODE_COORD_TYPE") {
      if (v != "TWOD_COORDS" && v != "NO_COORDS")
        throw InputError(at(line, k.key), k.value, "unsupported NODE_COORD_TYPE", "TWOD_COORDS, NO_COORDS");
    } else if (k.key == "DISPLAY_DATA_TYPE") {
      if (v != "COORD_DISPLAY" && v != "TWOD_DISPLAY" && v != "NO_DISPLAY")
        throw InputError(at(line, k.key), k.value, "unknown DISPLAY_DATA_TYPE", "COORD_DISPLAY, TWOD_DISPLAY, NO_DISPLAY");
    }
  }

  void need_dimension(int line, const std::string& section_name) const {
    if (n_ == 0)
      throw InputError(at(line, "DIMENSION"), section_name, "missing DIMENSION before " + section_name,
                       "DIMENSION : <number of nodes> in the specification part");
  }

  bool is_keyword(const std::string& tok) const {
    const std::string u = to_upper(tok);
    std::string key = u.substr(0, u.find(':'));
    return key == "EOF" || contains(kHeaderKeys, key) || contains(kSections, key) ||
           (key.size() > 8 && key.compare(key.size() - 8, 8, "_SECTION") == 0);
  }

  /// NODE_COORD_SECTION / DISPLAY_DATA_SECTION: DIMENSION lines `id x y`, ids 1..n each once, any order.
  std::size_t coord_section(const std::string& key, std::size_t header_index, std::vector<Eigen::Vector2d>& out) {
    need_dimension(static_cast<int>(header_index) + 1, key);
    out.assign(n_, Eigen::Vector2d::Zero());
    std::vector<int> given_on(n_, 0);
    std::size_t count = 0;
    std::size_t i = header_index + 1;
    const std::string want = "DIMENSION = " + std::to_string(n_) + " lines `id x y`";
    while (count < n_) {
      if (i >= lines_.size())
        throw InputError(at(last_line(), key), std::to_string(count) + " nodes",
                         "fewer coordinates than DIMENSION: end of file after " + std::to_string(count) + " of " +
                             std::to_string(n_) + " nodes",
                         want);
      const std::string t = trim(lines_[i]);
      const int line = static_cast<int>(i) + 1;
      if (t.empty()) {
        ++i;
        continue;
      }
      const auto tok = split_ws(t);
      if (!starts_like_number(tok[0]) && is_keyword(tok[0]))
        throw InputError(at(line, key), tok[0],
                         "fewer coordinates than DIMENSION: section ends after " + std::to_string(count) + " of " +
                             std::to_string(n_) + " nodes",
                         want);
      long long id = 0;
      if (!parse_integer(tok[0], id)) throw InputError(at(line, key), tok[0], "node id is not an integer", want);
      if (id < 1 || id > static_cast<long long>(n_))
        throw InputError(at(line, key), tok[0], "node id out of range", "1.." + std::to_string(n_));
      const std::size_t idx = static_cast<std::size_t>(id - 1);
      if (given_on[idx] != 0)
        throw InputError(at(line, key), tok[0], "duplicate node id (first on line " + std::to_string(given_on[idx]) + ")",
                         "each id 1.." + std::to_string(n_) + " once");
      if (tok.size() != 3)
        throw InputError(at(line, key), t, "expected 3 fields `id x y`, got " + std::to_string(tok.size()), want);
      for (int c = 0; c < 2; ++c) {
        double v = 0;
        if (!parse_number(tok[static_cast<std::size_t>(c) + 1], v))
          throw InputError(at(line, key), tok[static_cast<std::size_t>(c) + 1],
                           std::string(c == 0 ? "x" : "y") + " coordinate of node " + tok[0] + " is not a finite number",
                           "a decimal number, e.g. 12.5 or 1.25e+01");
        if (std::abs(v) > kMaxCoordinate)  // found by the fuzzer: 1e200 gave infinite EUC and NaN GEO distances
          throw InputError(at(line, key), tok[static_cast<std::size_t>(c) + 1],
                           std::string(c == 0 ? "x" : "y") + " coordinate of node " + tok[0] + " is too large",
                           "|coordinate| <= 1e15 (distances must stay finite and exact to the unit)");
        out[idx][c] = v;
      }
      given_on[idx] = line;
      ++count;
      ++i;
    }
    return i;
  }

  /// EDGE_WEIGHT_SECTION: the matrix cells of EDGE_WEIGHT_FORMAT in order; numbers may span lines.
  std::size_t weight_section(std::size_t header_index) {
    const int header_line = static_cast<int>(header_index) + 1;
    const std::string key = "EDGE_WEIGHT_SECTION";
    need_dimension(header_line, key);
    if (weight_type_ != "EXPLICIT")
      throw InputError(at(header_line, "EDGE_WEIGHT_TYPE"), weight_type_.empty() ? "(missing)" : weight_type_,
                       "EDGE_WEIGHT_SECTION needs EDGE_WEIGHT_TYPE : EXPLICIT before it", "EXPLICIT");
    if (format_.empty() || format_ == "FUNCTION")
      throw InputError(at(header_line, "EDGE_WEIGHT_FORMAT"), format_.empty() ? "(missing)" : format_,
                       "EDGE_WEIGHT_SECTION needs a matrix EDGE_WEIGHT_FORMAT before it",
                       join(std::vector<std::string>(kFormats.begin() + 1, kFormats.end())));
    if (n_ > static_cast<std::size_t>(kMaxExplicitDimension))
      throw InputError(at(key_line_["DIMENSION"], "DIMENSION"), std::to_string(n_), "too many nodes for an explicit matrix",
                       "1.." + std::to_string(kMaxExplicitDimension));
    MatrixCursor cell(format_, n_);
    // Each weight takes at least two bytes (a digit and a separator): refuse a short file before allocating n^2.
    std::size_t bytes_left = 0;
    for (std::size_t k = header_index + 1; k < lines_.size(); ++k) bytes_left += lines_[k].size() + 1;
    if (cell.total() > (bytes_left + 1) / 2)
      throw InputError(at(last_line(), key), std::to_string(bytes_left) + " bytes left",
                       "too few edge weights: the rest of the file cannot hold " + std::to_string(cell.total()) + " numbers",
                       std::to_string(cell.total()) + " numbers for " + format_ + " with DIMENSION = " + std::to_string(n_));
    matrix_.assign(n_ * n_, 0.0);
    const std::string want = std::to_string(cell.total()) + " numbers for " + format_ + " with DIMENSION = " + std::to_string(n_);
    std::size_t count = 0;
    std::size_t i = header_index + 1;
    while (count < cell.total()) {
      if (i >= lines_.size())
        throw InputError(at(last_line(), key), std::to_string(count) + " numbers",
                         "end of file inside EDGE_WEIGHT_SECTION: too few edge weights", want);
      const std::string t = trim(lines_[i]);
      const int line = static_cast<int>(i) + 1;
      if (t.empty()) {
        ++i;
        continue;
      }
      const auto tok = split_ws(t);
      if (!starts_like_number(tok[0]) && is_keyword(tok[0]))
        throw InputError(at(line, key), tok[0],
                         "too few edge weights: section ends after " + std::to_string(count) + " numbers", want);
      for (const auto& s : tok) {
        if (count == cell.total())
          throw InputError(at(line, key), s, "more edge weights than the format declares", want);
        double w = 0;
        if (!parse_number(s, w)) throw InputError(at(line, key), s, "edge weight is not a finite number", "decimal numbers");
        if (w < 0) throw InputError(at(line, key), s, "negative edge weight", "weights >= 0");
        const std::size_t r = cell.row(), c = cell.col();
        if (r != c) {
          matrix_[r * n_ + c] = w;
          if (cell.symmetric_fill()) matrix_[c * n_ + r] = w;
        }  // the diagonal (often 0 or a large "forbidden" value) is ignored: staying put costs nothing
        cell.advance();
        ++count;
      }
      ++i;
    }
    return i;
  }

  std::size_t section(const std::string& key, std::size_t index) {
    if (key == "NODE_COORD_SECTION") return coord_section(key, index, coords_);
    if (key == "DISPLAY_DATA_SECTION") return coord_section(key, index, display_);
    return weight_section(index);
  }

  TsplibInstance finish() {
    if (n_ == 0)
      throw InputError(at(last_line(), "DIMENSION"), "", "missing DIMENSION", "DIMENSION : <number of nodes>");
    if (weight_type_.empty())
      throw InputError(at(last_line(), "EDGE_WEIGHT_TYPE"), "", "missing EDGE_WEIGHT_TYPE", kSupportedTypes);
    TsplibInstance inst;
    inst.name = name_;
    inst.type = type_.empty() ? "TSP" : type_;
    inst.edge_weight_type = weight_type_;
    inst.edge_weight_format = format_;
    inst.dimension = n_;
    inst.comment = comment_;
    for (std::size_t k = 0; k < n_; ++k) inst.labels.push_back(std::to_string(k + 1));
    if (weight_type_ == "EXPLICIT") {
      if (!section_line_.count("EDGE_WEIGHT_SECTION"))
        throw InputError(at(last_line(), "EDGE_WEIGHT_SECTION"), "", "EDGE_WEIGHT_TYPE : EXPLICIT without EDGE_WEIGHT_SECTION",
                         "an EDGE_WEIGHT_SECTION with the matrix");
      if (inst.type == "TSP") check_symmetric();
      inst.coords = !display_.empty() ? display_ : coords_;
      inst.cost = std::make_shared<MatrixCost>(n_, std::move(matrix_), "tsplib:EXPLICIT");
    } else {
      if (!format_.empty() && format_ != "FUNCTION")
        throw InputError(at(key_line_["EDGE_WEIGHT_FORMAT"], "EDGE_WEIGHT_FORMAT"), format_,
                         "a matrix format needs EDGE_WEIGHT_TYPE : EXPLICIT", "FUNCTION (or omit it) for " + weight_type_);
      if (!section_line_.count("NODE_COORD_SECTION"))
        throw InputError(at(last_line(), "NODE_COORD_SECTION"), "0 nodes",
                         "fewer coordinates than DIMENSION: no NODE_COORD_SECTION",
                         "DIMENSION = " + std::to_string(n_) + " lines `id x y`");
      inst.coords = coords_;
      inst.cost = make_tsplib_cost(weight_type_, coords_);
    }
    return inst;
  }

  void check_symmetric() const {
    for (std::size_t r = 0; r < n_; ++r)
      for (std::size_t c = r + 1; c < n_; ++c)
        if (matrix_[r * n_ + c] != matrix_[c * n_ + r]) {
          std::ostringstream os;
          os << "d(" << r + 1 << "," << c + 1 << ") = " << matrix_[r * n_ + c] << " but d(" << c + 1 << "," << r + 1
             << ") = " << matrix_[c * n_ + r];
          throw InputError(at(key_line_.count("TYPE") ? key_line_.at("TYPE") : section_line_.at("EDGE_WEIGHT_SECTION"), "TYPE"),
                           os.str(), "TYPE : TSP declares a symmetric problem but the matrix is asymmetric",
                           "TYPE : ATSP for asymmetric costs");
        }
  }

  std::string source_;
  std::vector<std::string> lines_;
  std::map<std::string, int> key_line_, section_line_;
  std::string last_section_;
  std::string name_, type_, weight_type_, format_, comment_;
  std::size_t n_ = 0;
  std::vector<Eigen::Vector2d> coords_, display_;
  std::vector<double> matrix_;
};

// ---------------------------------------------------------------- .tour parser

std::vector<int> parse_tour_text(const std::string& text, const std::string& source) {
  const auto lines = split_lines(text);
  bool any = false;
  for (const auto& l : lines)
    if (!trim(l).empty()) any = true;
  if (!any) throw InputError({source, 1, ""}, "", "empty file", "a TSPLIB .tour file: NAME, TYPE : TOUR, DIMENSION, TOUR_SECTION");
  const std::vector<std::string> keys = {"NAME", "COMMENT", "TYPE", "DIMENSION"};
  const int last = static_cast<int>(lines.size());
  std::size_t dim = 0;
  int dim_line = 0;
  bool have_tour = false;
  std::vector<int> order;
  std::size_t i = 0;
  while (i < lines.size()) {
    const std::string t = trim(lines[i]);
    const int line = static_cast<int>(i) + 1;
    if (t.empty()) {
      ++i;
      continue;
    }
    const KeyLine k = split_key(t);
    if (k.key.empty()) throw InputError({source, line, ""}, t, "line without a keyword", "KEY : value");
    if (k.key == "EOF") break;
    if (starts_like_number(k.key))
      throw InputError({source, line, have_tour ? "TOUR_SECTION" : ""}, t,
                       have_tour ? "numbers after the tour's -1 (pickopt reads one tour per file)" : "number outside TOUR_SECTION",
                       "keywords NAME, COMMENT, TYPE, DIMENSION, TOUR_SECTION, EOF");
    if (k.key == "TOUR_SECTION") {
      if (have_tour) throw InputError({source, line, k.key}, k.key, "TOUR_SECTION repeated", "one TOUR_SECTION");
      have_tour = true;
      std::vector<int> seen_on;
      bool done = false;
      ++i;
      for (; i < lines.size() && !done; ++i) {
        const std::string lt = trim(lines[i]);
        if (lt.empty()) continue;
        const auto tok = split_ws(lt);
        const int l = static_cast<int>(i) + 1;
        if (!starts_like_number(tok[0])) break;  // next keyword: checked below as missing -1
        for (std::size_t q = 0; q < tok.size() && !done; ++q) {
          long long id = 0;
          if (!parse_integer(tok[q], id)) throw InputError({source, l, k.key}, tok[q], "node id is not an integer", "integers, ended by -1");
          if (id == -1) {
            done = true;
            if (q + 1 < tok.size() && tok[q + 1] != "-1")
              throw InputError({source, l, k.key}, tok[q + 1], "numbers after the tour's -1 (pickopt reads one tour per file)", "-1");
            break;
          }
          const long long hi = dim > 0 ? static_cast<long long>(dim) : static_cast<long long>(kMaxDimension);
          if (id < 1 || id > hi)
            throw InputError({source, l, k.key}, tok[q], "node id out of range", "1.." + std::to_string(hi));
          const std::size_t idx = static_cast<std::size_t>(id - 1);
          if (seen_on.size() <= idx) seen_on.resize(idx + 1, 0);
          if (seen_on[idx] != 0)
            throw InputError({source, l, k.key}, tok[q], "node visited twice (first on line " + std::to_string(seen_on[idx]) + ")",
                             "each node once");
          seen_on[idx] = l;
          order.push_back(static_cast<int>(idx));
        }
      }
      if (!done)
        throw InputError({source, i < lines.size() ? static_cast<int>(i) + 1 : last, k.key}, std::to_string(order.size()) + " nodes",
                         "TOUR_SECTION not terminated by -1", "node ids followed by -1");
      // An optional extra -1 closes the section (TSPLIB95 1.3).
      while (i < lines.size() && trim(lines[i]).empty()) ++i;
      if (i < lines.size() && trim(lines[i]) == "-1") ++i;
      if (dim > 0 && order.size() != dim)
        throw InputError({source, dim_line, "DIMENSION"}, std::to_string(order.size()) + " nodes",
                         "tour length differs from DIMENSION", std::to_string(dim) + " nodes");
      if (dim == 0)
        for (int v : order)
          if (static_cast<std::size_t>(v) >= order.size())
            throw InputError({source, line, k.key}, std::to_string(v + 1), "ids are not 1..n for a tour of " + std::to_string(order.size()) + " nodes",
                             "a permutation of 1..n (or give DIMENSION)");
      continue;
    }
    if (!contains(keys, k.key))
      throw InputError({source, line, k.key}, k.key, "unknown keyword", "NAME, COMMENT, TYPE, DIMENSION, TOUR_SECTION, EOF");
    if (!k.has_colon) throw InputError({source, line, k.key}, t, "expected `" + k.key + " : value`", "KEY : value or KEY: value");
    if (have_tour && k.key == "DIMENSION")
      throw InputError({source, line, k.key}, k.value, "DIMENSION after TOUR_SECTION", "DIMENSION before TOUR_SECTION");
    if (k.key == "TYPE" && to_upper(k.value) != "TOUR")
      throw InputError({source, line, k.key}, k.value, "not a tour file", "TYPE : TOUR");
    if (k.key == "DIMENSION") {
      long long d = 0;
      if (!parse_integer(k.value, d) || d < 1 || d > kMaxDimension)
        throw InputError({source, line, k.key}, k.value, "DIMENSION must be a positive integer", "1.." + std::to_string(kMaxDimension));
      dim = static_cast<std::size_t>(d);
      dim_line = line;
    }
    ++i;
  }
  if (!have_tour) throw InputError({source, last, "TOUR_SECTION"}, "", "missing TOUR_SECTION", "TOUR_SECTION with node ids ended by -1");
  return order;
}

std::string shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace

// ---------------------------------------------------------------- public functions

double tsplib_euc_2d(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const double dx = a.x() - b.x(), dy = a.y() - b.y();
  return nint(std::sqrt(dx * dx + dy * dy));  // TSPLIB95 2.1
}

double tsplib_ceil_2d(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const double dx = a.x() - b.x(), dy = a.y() - b.y();
  return std::ceil(std::sqrt(dx * dx + dy * dy));  // TSPLIB95 2.5
}

double tsplib_att(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const double dx = a.x() - b.x(), dy = a.y() - b.y();
  const double r = std::sqrt((dx * dx + dy * dy) / 10.0);  // TSPLIB95 2.5 pseudo-Euclidean
  const double t = nint(r);
  return t < r ? t + 1.0 : t;
}

double tsplib_geo(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return geo_from_radians(geo_radians(a.x()), geo_radians(a.y()), geo_radians(b.x()), geo_radians(b.y()));
}

std::shared_ptr<const CostModel> make_tsplib_cost(const std::string& edge_weight_type, std::vector<Eigen::Vector2d> coords) {
  Metric m{};
  const std::string t = to_upper(edge_weight_type);
  if (!metric_of(t, m))
    throw InputError({"option", 0, "EDGE_WEIGHT_TYPE"}, edge_weight_type, "not a TSPLIB coordinate distance",
                     "EUC_2D, CEIL_2D, ATT, GEO");
  return std::make_shared<TsplibCoordCost>(m, t, std::move(coords));
}

TsplibInstance parse_tsplib(const std::string& text, const std::string& source) { return TspParser(text, source).run(); }

TsplibInstance read_tsplib(const std::string& path) {
  return parse_tsplib(read_text_file(path, "TSPLIB file", "an existing readable .tsp file"), path);
}

std::string format_tsplib_tour(const std::string& name, const std::vector<int>& order, double length) {
  std::vector<char> seen(order.size(), 0);
  for (int v : order) {
    if (v < 0 || static_cast<std::size_t>(v) >= order.size() || seen[static_cast<std::size_t>(v)]++)
      throw std::invalid_argument("format_tsplib_tour: order is not a permutation of 0..n-1 (entry " + std::to_string(v) + ")");
  }
  std::string clean = name;
  std::replace(clean.begin(), clean.end(), '\n', ' ');
  std::replace(clean.begin(), clean.end(), '\r', ' ');
  std::ostringstream os;
  os << "NAME : " << clean << "\n"
     << "COMMENT : Length = " << shortest(length) << "\n"
     << "TYPE : TOUR\n"
     << "DIMENSION : " << order.size() << "\n"
     << "TOUR_SECTION\n";
  for (int v : order) os << v + 1 << "\n";
  os << "-1\nEOF\n";
  return os.str();
}

std::vector<int> parse_tsplib_tour(const std::string& text, const std::string& source) { return parse_tour_text(text, source); }

std::vector<int> read_tsplib_tour(const std::string& path) {
  return parse_tsplib_tour(read_text_file(path, "TSPLIB tour file", "an existing readable .tour file"), path);
}

}  // namespace pickopt
