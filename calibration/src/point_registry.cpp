// The point-pair method registry: one line per method in registered().
#include <functional>

#include "pickopt/calibration/point_methods.hpp"
#include "pickopt/core/errors.hpp"

namespace pickopt::calibration {
namespace {

struct Entry {
  PointMethodInfo info;
  std::function<PointMethod(const Settings&)> make;
};

template <class M>
Entry entry() {
  PointMethodInfo info{M::name, M::summary, 3, M::option_table().describe()};
  if constexpr (requires { M::min_pairs; }) info.min_pairs = M::min_pairs;
  return {info, [](const Settings& settings) {
            M method;
            M::option_table().apply(method.options, settings);
            return PointMethod(method);
          }};
}

const std::vector<Entry>& registered() {
  static const std::vector<Entry> methods{
      entry<AffineLs>(),
      entry<RigidSvd>(),
      entry<CeresSe3>(),
      entry<IpoptOrthogonal>(),
      entry<NloptOrthogonal>(),
  };
  return methods;
}

}  // namespace

std::vector<PointMethodInfo> point_methods() {
  std::vector<PointMethodInfo> out;
  for (const auto& e : registered()) out.push_back(e.info);
  return out;
}

PointMethod make_point_method(const std::string& name, const Settings& settings) {
  std::string names;
  for (const auto& e : registered()) {
    if (e.info.name == name) return e.make(settings);
    names += (names.empty() ? "" : ", ") + e.info.name;
  }
  throw InputError({"command line", 0, "--method"}, name, "unknown point-pair calibration method", names);
}

}  // namespace pickopt::calibration
