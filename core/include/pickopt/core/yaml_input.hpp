#pragma once
// The one way pickopt reads YAML (robot descriptions, experiment descriptors, camera intrinsics, calibration
// files, camodocal pose pairs). Include only from sources that link yaml-cpp.
// load_yaml() refuses, with file and line: syntax errors, nesting deeper than kMaxNestingDepth (checked
// before yaml-cpp recurses), more than kMaxYamlNodes nodes counted through aliases (alias bombs), a key that is
// not a plain scalar, and a key given twice in one mapping (yaml-cpp would keep the first silently).
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "pickopt/core/errors.hpp"

namespace pickopt {

inline constexpr std::size_t kMaxYamlNodes = 1'000'000;

YAML::Node load_yaml(const std::string& text, const std::string& source);

/// Typed access to a loaded document with errors at file:line: key. A mapping or sequence where a single
/// value is expected is an InputError, never a yaml-cpp exception.
struct YamlReader {
  std::string source;

  InputError::Where at(const YAML::Node& n, const std::string& key) const;
  /// The mapping `map` may hold only `keys`; an unknown key names the nearest known one.
  void only(const YAML::Node& map, const std::set<std::string>& keys, const std::string& path) const;
  std::string text(const YAML::Node& n, const std::string& key) const;
  double real(const YAML::Node& n, const std::string& key, double lo = -std::numeric_limits<double>::infinity(),
              double hi = std::numeric_limits<double>::infinity()) const;
  std::uint64_t count(const YAML::Node& n, const std::string& key, std::uint64_t lo,
                      std::uint64_t hi = std::numeric_limits<std::uint64_t>::max()) const;
  bool boolean(const YAML::Node& n, const std::string& key) const;
};

}  // namespace pickopt
