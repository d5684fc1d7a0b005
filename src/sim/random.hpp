// Portable, seeded randomness for the simulator. std::uniform_real_distribution and friends differ
// between standard libraries, so the same seed would not give the same world everywhere; these
// helpers are defined bit for bit.
#pragma once

#include <cmath>
#include <cstdint>

namespace trav_costmap::sim::detail {

inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// Hash of several integers, for stateless per-pixel / per-vertex noise.
inline std::uint64_t hash3(std::uint64_t a, std::uint64_t b, std::uint64_t c) {
  return splitmix64(a ^ splitmix64(b ^ splitmix64(c)));
}

/// Uniform in [0, 1) from 64 random bits.
inline double toUnit(std::uint64_t bits) { return double(bits >> 11) * (1.0 / 9007199254740992.0); }

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(splitmix64(seed ^ 0x5DEECE66Dull)) {}
  std::uint64_t next() {
    state_ += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return toUnit(next()); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal (Box–Muller, one value per call).
  double normal() {
    double u1 = uniform();
    if (u1 < 1e-300) u1 = 1e-300;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * uniform());
  }

 private:
  std::uint64_t state_;
};

/// Smooth value noise in [-1, 1] on the integer lattice of (x, y), seeded.
inline double valueNoise(double x, double y, std::uint64_t seed) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  const double u = x - fx, v = y - fy;
  auto lattice = [&](std::int64_t i, std::int64_t j) {
    return 2.0 * toUnit(hash3(seed, static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(j))) - 1.0;
  };
  auto fade = [](double t) { return t * t * t * (t * (t * 6 - 15) + 10); };
  const double su = fade(u), sv = fade(v);
  const double a = lattice(ix, iy), b = lattice(ix + 1, iy), c = lattice(ix, iy + 1), d = lattice(ix + 1, iy + 1);
  return (a + (b - a) * su) + ((c + (d - c) * su) - (a + (b - a) * su)) * sv;
}

}  // namespace trav_costmap::sim::detail
