// Compiled with -ffast-math -fopenmp-simd under GCC (core/CMakeLists.txt), which makes <cmath> declare the
// libmvec vector variants of atan2 so the loop below calls them; nothing else lives in this file.
#include "pickopt/core/angles.hpp"

#include <cmath>
#include <cstddef>
#include <stdexcept>

namespace pickopt {
namespace {

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
__attribute__((target_clones("avx2", "default")))
#endif
void atan2_loop(const double* y, const double* x, double* out, std::size_t n) {
#pragma omp simd
  for (std::size_t i = 0; i < n; ++i) out[i] = std::atan2(y[i], x[i]);
}

}  // namespace

void atan2_batch(std::span<const double> y, std::span<const double> x, std::span<double> out) {
  if (y.size() != x.size() || out.size() != x.size())
    throw std::invalid_argument("atan2_batch: spans of different sizes");
  atan2_loop(y.data(), x.data(), out.data(), out.size());
}

}  // namespace pickopt
