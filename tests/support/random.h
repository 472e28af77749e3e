// Random cases from a fixed seed, the same on every standard library (std::uniform_real_distribution
// is not specified bit for bit): 53 random bits of a 64-bit Mersenne twister as a double in [0, 1).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include <glm/vec3.hpp>

namespace zs::testing_support {

class Random {
 public:
  explicit Random(uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// A uniformly distributed unit vector.
  glm::dvec3 direction() {
    const double z = uniform(-1, 1), phi = uniform(0, 2 * M_PI);
    const double r = std::sqrt(std::max(0.0, 1 - z * z));
    return {r * std::cos(phi), r * std::sin(phi), z};
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace zs::testing_support
