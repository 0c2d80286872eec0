#pragma once
// Reproducible randomness (see shared/DEPENDENCIES.md): a PCG32 engine whose whole output is specified,
// mapped to numbers by documented formulas rather than std:: distributions (which differ between
// standard libraries). Per-run streams are derived from (master seed, run index) so results do not
// depend on thread count or execution order.
#include <cstdint>
#include <pcg_random.hpp>

namespace pickopt {

class Rng {
 public:
  /// Stream `stream` of master seed `seed`: pcg32(seed, stream) — distinct streams are independent.
  explicit Rng(std::uint64_t seed, std::uint64_t stream = 0) : engine_(seed, stream) {}

  std::uint32_t next_u32() { return engine_(); }
  std::uint64_t next_u64() {
    const std::uint64_t hi = engine_();
    return (hi << 32) | engine_();
  }
  /// Uniform in [0, 1): top 53 bits of next_u64() times 2^-53.
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, bound): PCG's bounded draw (rejection sampling, specified by pcg-cpp).
  std::uint32_t below(std::uint32_t bound) { return engine_(bound); }
  /// Standard normal by Box–Muller on two uniform() draws (one value per call; the twin is discarded).
  double normal();
  /// Fork an independent generator for sub-task `key` (e.g. a run index) without touching this one's state.
  static Rng for_run(std::uint64_t master_seed, std::uint64_t run_key) { return Rng(master_seed, run_key); }

 private:
  pcg32 engine_;
};

}  // namespace pickopt
