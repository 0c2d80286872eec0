// The one YAML loader with its guards (see yaml_input.hpp).
#include "pickopt/core/yaml_input.hpp"

#include <yaml-cpp/depthguard.h>

#include <utility>

#include "pickopt/core/text_io.hpp"

namespace pickopt {
namespace {

InputError::Where where_of(const std::string& source, const YAML::Node& n, const std::string& key) {
  const auto m = n.Mark();
  return {source, m.is_null() || m.line < 0 ? 0 : m.line + 1, key};
}

// Iterative walk (no recursion on hostile depth): count nodes through aliases, check keys.
void check_tree(const YAML::Node& root, const std::string& source) {
  std::vector<std::pair<YAML::Node, int>> stack{{root, 0}};
  std::size_t visited = 0;
  while (!stack.empty()) {
    auto [node, depth] = stack.back();
    stack.pop_back();
    if (++visited > kMaxYamlNodes)
      throw InputError(where_of(source, node, ""), "", "too many nodes (aliases expanded)",
                       "at most " + std::to_string(kMaxYamlNodes) + " values");
    if (depth > kMaxNestingDepth)
      throw InputError(where_of(source, node, "nesting"), "", "nested too deeply",
                       "at most " + std::to_string(kMaxNestingDepth) + " levels");
    if (node.IsSequence()) {
      for (const auto& child : node) stack.emplace_back(child, depth + 1);
    } else if (node.IsMap()) {
      std::set<std::string> seen;
      for (const auto& kv : node) {
        if (!kv.first.IsScalar())
          throw InputError(where_of(source, kv.first, ""), "", "a mapping key must be a plain value, not a list or mapping");
        const std::string key = kv.first.Scalar();
        if (!seen.insert(key).second)
          throw InputError(where_of(source, kv.first, key), key, "key given twice in the same mapping", "each key once");
        stack.emplace_back(kv.second, depth + 1);
      }
    }
  }
}

}  // namespace

YAML::Node load_yaml(const std::string& text, const std::string& source) {
  check_nesting_depth(text, source);  // flow collections [ { before yaml-cpp recurses
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {  // yaml-cpp's own guard (about 500 block levels) says "bad file"
    throw InputError({source, e.mark.line >= 0 ? e.mark.line + 1 : 0, "nesting"}, "", "nested too deeply",
                     "at most " + std::to_string(kMaxNestingDepth) + " levels");
  } catch (const YAML::Exception& e) {
    // yaml-cpp's own messages name no input bytes beyond what printable() escapes in InputError
    throw InputError({source, e.mark.line >= 0 ? e.mark.line + 1 : 0, ""}, "", "YAML syntax error: " + e.msg);
  }
  check_tree(root, source);
  return root;
}

InputError::Where YamlReader::at(const YAML::Node& n, const std::string& key) const { return where_of(source, n, key); }

void YamlReader::only(const YAML::Node& map, const std::set<std::string>& keys, const std::string& path) const {
  std::string list;
  for (const auto& a : keys) list += (list.empty() ? "" : ", ") + a;
  if (!map.IsMap()) throw InputError(at(map, path), "", "expected a mapping", list);
  const std::vector<std::string> names(keys.begin(), keys.end());
  for (const auto& kv : map) {
    const std::string k = kv.first.Scalar();
    if (!keys.count(k))
      throw InputError(at(kv.first, path.empty() ? k : path + "." + k), k, "unknown key" + did_you_mean(k, names), list);
  }
}

std::string YamlReader::text(const YAML::Node& n, const std::string& key) const {
  if (n.IsMap()) throw InputError(at(n, key), "", "expected a single value, got a mapping");
  if (n.IsSequence()) throw InputError(at(n, key), "", "expected a single value, got a list");
  if (!n.IsScalar()) throw InputError(at(n, key), "", "expected a value, got nothing");
  return n.Scalar();
}

double YamlReader::real(const YAML::Node& n, const std::string& key, double lo, double hi) const {
  return parse_real(text(n, key), at(n, key), lo, hi);
}

std::uint64_t YamlReader::count(const YAML::Node& n, const std::string& key, std::uint64_t lo, std::uint64_t hi) const {
  return parse_unsigned(text(n, key), at(n, key), lo, hi);
}

bool YamlReader::boolean(const YAML::Node& n, const std::string& key) const { return parse_bool(text(n, key), at(n, key)); }

}  // namespace pickopt
