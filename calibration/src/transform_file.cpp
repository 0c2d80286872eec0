#include "pickopt/calibration/transform_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <yaml-cpp/yaml.h>

#include <cmath>

#include "pickopt/core/errors.hpp"
#include "pickopt/core/yaml_input.hpp"
#include "pickopt/core/text_io.hpp"

namespace pickopt::calibration {
namespace {

std::string num(double v) { return fmt::format("{:.17g}", v); }

std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) q += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return q + "\"";
}

}  // namespace

void check_frame_name(const std::string& name, const InputError::Where& where) {
  // tf2 frame ids: printable text; a control character would not survive the YAML round trip (fuzzer finding)
  const bool printable_ascii = std::all_of(name.begin(), name.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u >= 0x20 && u != 0x7F;
  });
  if (name.empty() || name.size() > 256 || !printable_ascii)
    throw InputError(where, name, name.empty() ? "empty frame name" : "frame name with control characters or too long",
                     "1..256 printable characters, e.g. base_link, camera_color_optical_frame");
}

Eigen::Vector3d StaticTransform::apply(const Eigen::Vector3d& p) const {
  return (affine ? *affine * p : rotation * p) + translation;
}

std::string static_transform_yaml(const StaticTransform& tf) {
  check_frame_name(tf.parent_frame, {"option", 0, "parent frame"});
  check_frame_name(tf.child_frame, {"option", 0, "child frame"});
  std::string s;
  s += "# camera pose in the robot base frame: p_parent = R(rotation) p_child + translation (metres)\n";
  s += "header:\n  frame_id: " + quoted(tf.parent_frame) + "\n";
  s += "child_frame_id: " + quoted(tf.child_frame) + "\n";
  s += "transform:\n";
  s += fmt::format("  translation:\n    x: {}\n    y: {}\n    z: {}\n", num(tf.translation.x()), num(tf.translation.y()),
                   num(tf.translation.z()));
  const Eigen::Quaterniond q = tf.rotation.normalized();
  s += fmt::format("  rotation:\n    x: {}\n    y: {}\n    z: {}\n    w: {}\n", num(q.x()), num(q.y()), num(q.z()),
                   num(q.w()));
  if (!tf.info.empty() || tf.affine) {
    s += "pickopt:\n";
    for (const auto& [k, v] : tf.info) s += "  " + k + ": " + quoted(v) + "\n";
    if (tf.affine) {
      s += "  # affine-ls: the raw 3x3 block (row-major); `pickopt transform` applies it instead of the rotation\n";
      s += "  affine_matrix: [";
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) s += (r || c ? ", " : "") + num((*tf.affine)(r, c));
      s += "]\n";
    }
  }
  return s;
}

StaticTransform static_transform_from_yaml(const std::string& text, const std::string& source) {
  const YAML::Node root = load_yaml(text, source);
  const std::string layout = "header.frame_id, child_frame_id, transform.translation.{x,y,z}, transform.rotation.{x,y,z,w}";
  if (!root.IsMap()) throw InputError({source, 1, ""}, "", "a calibration file must be a YAML mapping", layout);
  auto where = [&](const YAML::Node& n, const std::string& key) { return InputError::Where{source, n.Mark().line + 1, key}; };
  auto child = [&](const YAML::Node& parent, const std::string& key, const std::string& path) {
    if (!parent.IsMap()) throw InputError(where(parent, path), "", "expected a mapping", layout);
    const YAML::Node n = parent[key];
    if (!n) throw InputError(where(parent, path.empty() ? key : path + "." + key), "", "missing key", layout);
    return n;
  };
  auto number = [&](const YAML::Node& n, const std::string& key) {
    if (!n.IsScalar()) throw InputError(where(n, key), "", "expected a number", "a finite number");
    return parse_finite_double(n.as<std::string>(), where(n, key));
  };
  auto text_of = [&](const YAML::Node& n, const std::string& key) {
    if (!n.IsScalar()) throw InputError(where(n, key), "", "expected a frame name", "text");
    check_frame_name(n.Scalar(), where(n, key));
    return n.Scalar();
  };
  StaticTransform tf;
  tf.parent_frame = text_of(child(child(root, "header", ""), "frame_id", "header"), "header.frame_id");
  tf.child_frame = text_of(child(root, "child_frame_id", ""), "child_frame_id");
  const YAML::Node tr = child(child(root, "transform", ""), "translation", "transform");
  const YAML::Node rot = child(root["transform"], "rotation", "transform");
  for (int k = 0; k < 3; ++k) {
    const std::string key = std::string(1, "xyz"[k]);
    tf.translation[k] = number(child(tr, key, "transform.translation"), "transform.translation." + key);
  }
  double q[4];
  for (int k = 0; k < 4; ++k) {
    const std::string key = std::string(1, "xyzw"[k]);
    q[k] = number(child(rot, key, "transform.rotation"), "transform.rotation." + key);
  }
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(norm > 1e-9))
    throw InputError(where(rot, "transform.rotation"), "0", "the rotation quaternion is zero", "a unit quaternion x y z w");
  tf.rotation = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized();
  if (const YAML::Node p = root["pickopt"]; p && p.IsMap()) {
    for (const auto& kv : p) {
      const std::string k = kv.first.as<std::string>();
      if (k == "affine_matrix") continue;
      if (kv.second.IsScalar()) tf.info[k] = kv.second.as<std::string>();
    }
    if (const YAML::Node a = p["affine_matrix"]) {
      if (!a.IsSequence() || a.size() != 9)
        throw InputError(where(a, "pickopt.affine_matrix"), a.IsSequence() ? std::to_string(a.size()) + " values" : "not a list",
                         "the affine block must hold 9 numbers", "[r11, r12, r13, r21, ..., r33] row-major");
      Eigen::Matrix3d m;
      for (std::size_t i = 0; i < 9; ++i)
        m(static_cast<int>(i / 3), static_cast<int>(i % 3)) = number(a[i], "pickopt.affine_matrix");
      tf.affine = m;
    }
  }
  return tf;
}

StaticTransform load_static_transform(const std::string& path) {
  return static_transform_from_yaml(read_text_file(path, "calibration file", "a YAML file written by pickopt calibrate", ""), path);
}

}  // namespace pickopt::calibration
