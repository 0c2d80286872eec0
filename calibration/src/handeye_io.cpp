// Readers for hand–eye pose pairs: MoveIt pose_samples.json, camodocal OpenCV-YAML, CSV (see handeye_io.hpp).
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pickopt/calibration/handeye_io.hpp"
#include "pickopt/core/text_io.hpp"
#include "pickopt/core/yaml_input.hpp"

namespace pickopt::calibration {
namespace {

std::string read_text(const std::string& path) {
  // the one text reader: directories, missing files, oversized files and byte-order marks handled there
  return read_text_file(path, "pose file", "a readable MoveIt .json, OpenCV .yml or .csv pose file", "");
}

/// What a JSON value is, for messages: untrusted input is never dumped (a deep value would recurse).
std::string json_brief(const nlohmann::json& j) {
  if (j.is_array()) return fmt::format("an array of {}", j.size());
  if (j.is_object()) return fmt::format("an object of {} keys", j.size());
  if (j.is_string()) return "a string";
  if (j.is_number()) return fmt::format("{}", j.get<double>());
  return j.type_name();
}

/// A checked rigid transform from a row-major 4x4; the rotation is re-projected onto SO(3) after the check.
Eigen::Isometry3d checked_pose(const Eigen::Matrix4d& m, const InputError::Where& where) {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      if (!std::isfinite(m(r, c))) throw InputError(where, fmt::format("{}", m(r, c)), "pose entry is not finite", "finite numbers");
  const Eigen::Matrix3d rot = m.topLeftCorner<3, 3>();
  const double ortho = (rot.transpose() * rot - Eigen::Matrix3d::Identity()).norm();
  const double det = rot.determinant();
  if (ortho > 1e-6 || det < 0)
    throw InputError(where, fmt::format("|R^T R - I| = {:.3g}, det = {:.6g}", ortho, det),
                     "the 3x3 block of the pose is not a rotation", "a proper rotation (orthonormal, det +1) to 1e-6");
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
    throw InputError(where, fmt::format("{} {} {} {}", m(3, 0), m(3, 1), m(3, 2), m(3, 3)),
                     "the last row of a 4x4 pose must be 0 0 0 1", "0 0 0 1");
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = nearest_rotation(rot);
  t.translation() = m.topRightCorner<3, 1>();
  return t;
}

Eigen::Isometry3d pose_from_quaternion(const std::vector<double>& xyz_q, const InputError::Where& where) {
  // xyz_q = x, y, z, qx, qy, qz, qw
  Eigen::Quaterniond q(xyz_q[6], xyz_q[3], xyz_q[4], xyz_q[5]);
  const double n = q.norm();
  if (std::abs(n - 1.0) > 1e-3)
    throw InputError(where, fmt::format("|q| = {:.6g}", n), "quaternion is not unit length (wrong column order?)",
                     "a unit quaternion qx,qy,qz,qw to 1e-3");
  q.normalize();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = q.toRotationMatrix();
  t.translation() = Eigen::Vector3d(xyz_q[0], xyz_q[1], xyz_q[2]);
  return t;
}

// ---- MoveIt JSON ------------------------------------------------------------------------------------------------

/// 1-based line of the start of each element of the top-level array (nlohmann keeps no positions).
std::vector<int> top_level_element_lines(const std::string& text) {
  std::vector<int> lines;
  int line = 1, depth = 0;
  bool in_string = false, escaped = false, expecting = false;
  for (char c : text) {
    if (c == '\n') ++line;
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
      continue;
    }
    if (std::isspace(static_cast<unsigned char>(c))) continue;
    if (depth == 1 && expecting) {
      lines.push_back(line);
      expecting = false;
    }
    if (c == '"') in_string = true;
    else if (c == '[' || c == '{') {
      ++depth;
      if (depth == 1) expecting = true;
    } else if (c == ']' || c == '}') {
      --depth;
    } else if (c == ',' && depth == 1) {
      expecting = true;
    }
  }
  return lines;
}

Eigen::Matrix4d json_matrix(const nlohmann::json& j, const InputError::Where& where) {
  std::vector<double> v;
  auto number = [&](const nlohmann::json& x) {
    if (!x.is_number()) throw InputError(where, json_brief(x), "matrix entry is not a number", "16 numbers, row-major");
    v.push_back(x.get<double>());
  };
  if (j.is_array() && j.size() == 4 && std::all_of(j.begin(), j.end(), [](const nlohmann::json& r) { return r.is_array(); })) {
    for (const auto& row : j) {
      if (row.size() != 4) throw InputError(where, json_brief(row), "matrix row does not hold 4 numbers", "4x4 nested arrays");
      for (const auto& x : row) number(x);
    }
  } else if (j.is_array() && j.size() == 16) {
    for (const auto& x : j) number(x);
  } else {
    throw InputError(where, json_brief(j), "not a 4x4 matrix", "[[r00,r01,r02,t0],...,[0,0,0,1]] or 16 numbers");
  }
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = v[static_cast<std::size_t>(4 * r + c)];
  return m;
}

// ---- OpenCV YAML ------------------------------------------------------------------------------------------------

/// YAML text with the OpenCV "%YAML:1.0" directive blanked (line numbers kept).
YAML::Node load_opencv_yaml(const std::string& path) {
  std::string text = read_text(path);
  if (text.rfind("%YAML", 0) == 0) {
    const auto eol = text.find('\n');
    text.replace(0, eol == std::string::npos ? text.size() : eol, "");
  }
  return load_yaml(text, path);
}

Eigen::Matrix4d opencv_matrix(const YAML::Node& node, const std::string& path, const std::string& key) {
  const InputError::Where where{path, node.Mark().line + 1, key};
  if (!node.IsMap())
    throw InputError(where, "", "not an opencv-matrix mapping", "!!opencv-matrix with rows, cols, dt, data");
  const auto rows = node["rows"], cols = node["cols"], data = node["data"];
  if (!rows || !cols || !data || !data.IsSequence())
    throw InputError(where, "", "opencv-matrix without rows, cols and a data sequence", "rows: 4, cols: 4, data: [16 numbers]");
  int r = 0, c = 0;
  try {
    r = rows.as<int>();
    c = cols.as<int>();
  } catch (const YAML::Exception&) {
    throw InputError(where, "", "rows/cols are not integers", "rows: 4, cols: 4");
  }
  if (r != 4 || c != 4 || data.size() != 16)
    throw InputError(where, fmt::format("{}x{} with {} values", r, c, data.size()), "not a 4x4 matrix",
                     "rows: 4, cols: 4 and 16 data values");
  Eigen::Matrix4d m;
  for (std::size_t k = 0; k < 16; ++k) {
    const YAML::Node x = data[k];
    const InputError::Where at{path, x.Mark().line + 1, key};
    const std::string text = x.IsScalar() ? x.Scalar() : std::string("(not a scalar)");
    m(static_cast<int>(k / 4), static_cast<int>(k % 4)) = parse_finite_double(text, at);
  }
  return m;
}

// ---- CSV --------------------------------------------------------------------------------------------------------

struct CsvRows {
  std::vector<std::string> header;         ///< lower-case column names (empty when the file has none)
  std::vector<std::vector<double>> rows;   ///< file column order
  std::vector<int> lines;
};

CsvRows read_csv(const std::string& path) {
  const std::string text = read_text(path);
  CsvRows out;
  std::istringstream is(text);
  std::string raw;
  int line_no = 0;
  std::size_t width = 0;
  while (std::getline(is, raw)) {
    ++line_no;
    const std::string line = trim(raw);
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> cells = split_trimmed(line, ',');
    const bool first = out.rows.empty() && out.header.empty();
    if (first && !cells.empty() && !cells[0].empty() &&
        (std::isalpha(static_cast<unsigned char>(cells[0][0])) || cells[0][0] == '_')) {
      for (auto& h : cells) out.header.push_back(to_lower(h));
      width = cells.size();
      continue;
    }
    if (width == 0) width = cells.size();
    if (cells.size() != width)
      throw InputError({path, line_no, ""}, std::to_string(cells.size()) + " columns", "wrong column count",
                       std::to_string(width) + " columns like the " + (out.header.empty() ? "first row" : "header"));
    std::vector<double> row;
    for (std::size_t c = 0; c < cells.size(); ++c)
      row.push_back(parse_finite_double(cells[c], {path, line_no, out.header.empty() ? "column " + std::to_string(c + 1)
                                                                                     : out.header[c]}));
    out.rows.push_back(std::move(row));
    out.lines.push_back(line_no);
  }
  return out;
}

/// Column index of each wanted name in the header; unknown or missing columns throw.
std::vector<std::size_t> columns(const CsvRows& csv, const std::string& path, const std::vector<std::string>& wanted,
                                 const std::vector<std::string>& optional, const std::string& layout) {
  std::vector<std::size_t> idx;
  for (const auto& w : wanted) {
    const auto it = std::find(csv.header.begin(), csv.header.end(), w);
    if (it == csv.header.end()) throw InputError({path, 1, w}, "", "missing CSV column", layout);
    idx.push_back(static_cast<std::size_t>(it - csv.header.begin()));
  }
  for (const auto& h : csv.header)
    if (std::find(wanted.begin(), wanted.end(), h) == wanted.end() && std::find(optional.begin(), optional.end(), h) == optional.end())
      throw InputError({path, 1, h}, h, "unknown CSV column", layout);
  return idx;
}

const std::vector<std::string> kPairColumns{"fx", "fy", "fz", "fqx", "fqy", "fqz", "fqw",
                                            "mx", "my", "mz", "mqx", "mqy", "mqz", "mqw"};
const std::vector<std::string> kStreamColumns{"x", "y", "z", "qx", "qy", "qz", "qw"};
const char* kPairLayout = "[t,]fx,fy,fz,fqx,fqy,fqz,fqw,mx,my,mz,mqx,mqy,mqz,mqw (one row per pair)";
// How to give the camera stream, naming where the caller takes it from (e.g. a command-line option) when it says.
std::string camera_stream_hint(const InputError::Where& camera_stream, const std::string& what) {
  return "give the " + what + (camera_stream.key.empty() ? " as a second file" : " with " + camera_stream.key);
}
std::string stream_layout(const InputError::Where& camera_stream) {
  return "[t,]x,y,z,qx,qy,qz,qw (one stream per file; " + camera_stream_hint(camera_stream, "camera stream") + ")";
}

std::vector<Eigen::Isometry3d> read_stream(const std::string& path, const std::string& layout) {
  const CsvRows csv = read_csv(path);
  std::vector<std::size_t> idx;
  if (!csv.header.empty()) {
    idx = columns(csv, path, kStreamColumns, {"t"}, layout);
  } else if (!csv.rows.empty()) {
    const std::size_t w = csv.rows.front().size();
    if (w != 7 && w != 8)
      throw InputError({path, csv.lines.front(), ""}, std::to_string(w) + " columns", "a header-less pose stream needs 7 or 8 columns",
                       layout);
    for (std::size_t k = 0; k < 7; ++k) idx.push_back(k + (w == 8 ? 1 : 0));
  }
  std::vector<Eigen::Isometry3d> poses;
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    std::vector<double> v;
    for (auto c : idx) v.push_back(csv.rows[r][c]);
    poses.push_back(pose_from_quaternion(v, {path, csv.lines[r], "qx,qy,qz,qw"}));
  }
  return poses;
}

}  // namespace

PoseFileFormat detect_pose_file_format(const std::string& path) {
  const std::string ext = to_lower(std::filesystem::path(path).extension().string());
  if (ext == ".json") return PoseFileFormat::MoveItJson;
  if (ext == ".yml" || ext == ".yaml") return PoseFileFormat::OpenCvYaml;
  if (ext == ".csv" || ext == ".txt") return PoseFileFormat::Csv;
  const std::string text = read_text(path);
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && text[first] == '[') return PoseFileFormat::MoveItJson;
  if (text.rfind("%YAML", 0) == 0 || text.find("T1_0:") != std::string::npos) return PoseFileFormat::OpenCvYaml;
  return PoseFileFormat::Csv;
}

std::vector<PosePair> read_pose_pairs(const std::string& path, const std::string& camera_stream,
                                      const InputError::Where& camera_stream_where) {
  const PoseFileFormat f = detect_pose_file_format(path);
  if (!camera_stream.empty()) {
    const std::string& key = camera_stream_where.key;
    if (f != PoseFileFormat::Csv)
      throw InputError({path, 0, key.empty() ? "camera stream" : key}, camera_stream,
                       "a second pose file is only read with CSV pose streams",
                       "a robot stream CSV with a camera stream CSV" + (key.empty() ? "" : " (" + key + ")") +
                           ", or one pose-pair file alone");
    return read_csv_pose_streams(path, camera_stream, camera_stream_where);
  }
  switch (f) {
    case PoseFileFormat::MoveItJson: return read_moveit_pose_samples(path);
    case PoseFileFormat::OpenCvYaml: return read_opencv_pose_pairs(path);
    case PoseFileFormat::Csv: return read_csv_pose_pairs(path, camera_stream_where);
  }
  return {};
}

std::vector<PosePair> read_moveit_pose_samples(const std::string& path) {
  const std::string text = read_text(path);
  check_nesting_depth(text, path);  // before the parser (and any message) recurses into hostile depth
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::out_of_range& e) {  // e.g. a number beyond double ("1e400")
    throw InputError({path, 0, ""}, "", std::string("malformed JSON: ") + e.what(),
                     "MoveIt pose_samples.json with finite numbers");
  } catch (const nlohmann::json::parse_error& e) {
    const auto upto = std::min(text.size(), static_cast<std::size_t>(e.byte));
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(upto), '\n'));
    throw InputError({path, line, ""}, "", std::string("malformed JSON: ") + e.what(),
                     "MoveIt pose_samples.json: [[eef_wrt_world 4x4, object_wrt_sensor 4x4], ...]");
  }
  if (!j.is_array())
    throw InputError({path, 1, ""}, j.type_name(), "the top level is not an array of samples",
                     "[[eef_wrt_world 4x4, object_wrt_sensor 4x4], ...]");
  const auto lines = top_level_element_lines(text);
  std::vector<PosePair> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const int line = i < lines.size() ? lines[i] : 0;
    const auto& s = j[i];
    if (!s.is_array() || s.size() != 2)
      throw InputError({path, line, fmt::format("sample {}", i)}, json_brief(s), "a sample is not a pair of poses",
                       "[eef_wrt_world 4x4, object_wrt_sensor 4x4]");
    PosePair p;
    p.flange_in_base = checked_pose(json_matrix(s[0], {path, line, fmt::format("sample {} eef_wrt_world", i)}),
                                    {path, line, fmt::format("sample {} eef_wrt_world", i)});
    p.marker_in_camera = checked_pose(json_matrix(s[1], {path, line, fmt::format("sample {} object_wrt_sensor", i)}),
                                      {path, line, fmt::format("sample {} object_wrt_sensor", i)});
    out.push_back(p);
  }
  return out;
}

std::vector<PosePair> read_opencv_pose_pairs(const std::string& path) {
  const YAML::Node root = load_opencv_yaml(path);
  if (!root.IsMap())
    throw InputError({path, 1, ""}, "", "not an OpenCV FileStorage map", "T1_0, T2_0, T1_1, ... opencv-matrix entries");
  std::vector<PosePair> out;
  for (std::size_t i = 0;; ++i) {
    const std::string k1 = fmt::format("T1_{}", i), k2 = fmt::format("T2_{}", i);
    const YAML::Node a = root[k1], b = root[k2];
    if (!a && !b) break;
    if (!a || !b)
      throw InputError({path, (a ? a : b).Mark().line + 1, a ? k2 : k1}, "", "pose pair without its partner",
                       "both T1_i (base -> end effector) and T2_i (camera -> marker)");
    PosePair p;
    p.flange_in_base = checked_pose(opencv_matrix(a, path, k1), {path, a.Mark().line + 1, k1});
    p.marker_in_camera = checked_pose(opencv_matrix(b, path, k2), {path, b.Mark().line + 1, k2});
    out.push_back(p);
  }
  if (const YAML::Node fc = root["frameCount"]) {
    int n = -1;
    try {
      n = fc.as<int>();
    } catch (const YAML::Exception&) {
    }
    if (n != static_cast<int>(out.size()))
      throw InputError({path, fc.Mark().line + 1, "frameCount"}, fc.IsScalar() ? fc.Scalar() : "",
                       "frameCount does not match the T1_i/T2_i pairs found (numbered 0, 1, ... without gaps)",
                       std::to_string(out.size()));
  }
  if (out.empty())
    throw InputError({path, 0, "T1_0"}, "", "no pose pairs found", "T1_0, T2_0, T1_1, T2_1, ... opencv-matrix entries");
  return out;
}

std::vector<PosePair> read_csv_pose_pairs(const std::string& path, const InputError::Where& camera_stream_where) {
  const CsvRows csv = read_csv(path);
  if (csv.header.empty())
    throw InputError({path, csv.lines.empty() ? 0 : csv.lines.front(), ""}, "", "a pose-pair CSV needs a header", kPairLayout);
  if (std::find(csv.header.begin(), csv.header.end(), "fx") == csv.header.end() &&
      std::find(csv.header.begin(), csv.header.end(), "x") != csv.header.end())
    throw InputError({path, 1, ""}, "", "this is a single pose stream; " + camera_stream_hint(camera_stream_where, "matching camera stream"),
                     stream_layout(camera_stream_where));
  const auto idx = columns(csv, path, kPairColumns, {"t"}, kPairLayout);
  std::vector<PosePair> out;
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    std::vector<double> f, m;
    for (std::size_t k = 0; k < 7; ++k) f.push_back(csv.rows[r][idx[k]]);
    for (std::size_t k = 7; k < 14; ++k) m.push_back(csv.rows[r][idx[k]]);
    out.push_back({pose_from_quaternion(f, {path, csv.lines[r], "fqx,fqy,fqz,fqw"}),
                   pose_from_quaternion(m, {path, csv.lines[r], "mqx,mqy,mqz,mqw"})});
  }
  return out;
}

std::vector<PosePair> read_csv_pose_streams(const std::string& robot_path, const std::string& camera_path,
                                            const InputError::Where& camera_stream_where) {
  const std::string layout = stream_layout(camera_stream_where);
  const auto robot = read_stream(robot_path, layout);
  const auto camera = read_stream(camera_path, layout);
  if (robot.size() != camera.size())
    throw InputError({camera_path, 0, ""}, fmt::format("{} rows vs {} in {}", camera.size(), robot.size(), robot_path),
                     "the robot and camera streams must have the same number of rows (paired by order)", "equal row counts");
  std::vector<PosePair> out;
  for (std::size_t k = 0; k < robot.size(); ++k) out.push_back({robot[k], camera[k]});
  return out;
}

Eigen::Isometry3d read_opencv_transform(const std::string& path, const std::string& key) {
  const YAML::Node root = load_opencv_yaml(path);
  const YAML::Node n = root.IsMap() ? root[key] : YAML::Node();
  if (!n) throw InputError({path, 0, key}, "", "no such matrix in the file", key);
  return checked_pose(opencv_matrix(n, path, key), {path, n.Mark().line + 1, key});
}

}  // namespace pickopt::calibration
