#pragma once
// A seeded generator whose numbers are the same on every platform: std::mt19937_64 is specified
// bit for bit; the standard distributions are not, so uniforms are made from its bits here.
#include <cstdint>
#include <random>

namespace tumble {

class Random {
public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; } // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  std::uint64_t below(std::uint64_t n) { return engine_() % n; } // n << 2^64: bias negligible
  std::mt19937_64& engine() { return engine_; }

private:
  std::mt19937_64 engine_;
};

} // namespace tumble
