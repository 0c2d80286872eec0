// The point-pair method registry: one line per method in point_method_registry().
#include "pickopt/calibration/point_methods.hpp"

namespace pickopt::calibration {

const PointMethodRegistry& point_method_registry() {
  static const PointMethodRegistry registry = [] {
    PointMethodRegistry r("point-pair calibration method");
    r.add<AffineLs>(point_method_min_pairs<AffineLs>());
    r.add<RigidSvd>(point_method_min_pairs<RigidSvd>());
    r.add<CeresSe3>(point_method_min_pairs<CeresSe3>());
    r.add<IpoptOrthogonal>(point_method_min_pairs<IpoptOrthogonal>());
    r.add<NloptOrthogonal>(point_method_min_pairs<NloptOrthogonal>());
    return r;
  }();
  return registry;
}

std::vector<PointMethodInfo> point_methods() {
  std::vector<PointMethodInfo> out;
  for (const auto& e : point_method_registry().list()) out.push_back({e.name, e.summary, e.extra, e.options});
  return out;
}

PointMethod make_point_method(const std::string& name, const Settings& settings, const InputError::Where& where) {
  return point_method_registry().create(name, settings, where);
}

}  // namespace pickopt::calibration
