#pragma once
// The one definition of "gap" in pickopt (solvers, experiments, reports): (cost - reference) / |reference|, a
// fraction (0.05 = 5 %), over a reference that is a proven optimum, a certified lower bound or a reference entry's
// best; the column or metric name says which (gap_to_optimum, gap_to_bound, gap_to_reference). NaN when either value
// is not finite or the reference is 0.
#include <cmath>
#include <limits>

namespace pickopt {

inline double gap(double cost, double reference) {
  if (!std::isfinite(cost) || !std::isfinite(reference) || reference == 0) return std::numeric_limits<double>::quiet_NaN();
  return (cost - reference) / std::abs(reference);
}

}  // namespace pickopt
