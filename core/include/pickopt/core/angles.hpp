#pragma once
// Angles of many (y, x) pairs at once, for the closed-form IK: glibc's atan2 saves and restores the
// floating-point environment on every call, which stalls the pipeline and made it most of the IK's time.
#include <span>

namespace pickopt {

/// out[i] = atan2(y[i], x[i]) in [-pi, pi] for every i (spans of equal size; std::invalid_argument otherwise).
/// With GCC on x86-64 this runs glibc's vector atan2 (libmvec, within 4 ulp of std::atan2), with AVX2 where the
/// CPU has it; elsewhere it is std::atan2 element by element.
void atan2_batch(std::span<const double> y, std::span<const double> x, std::span<double> out);

}  // namespace pickopt
