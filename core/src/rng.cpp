#include "pickopt/core/rng.hpp"

#include <cmath>

namespace pickopt {

double Rng::normal() {
  // Box–Muller: u1 in (0, 1] so log(u1) is finite.
  const double u1 = 1.0 - uniform();
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

}  // namespace pickopt
