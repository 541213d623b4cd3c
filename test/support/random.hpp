// Deterministic random inputs for property tests.
#pragma once

#include <random>

#include "fullact/common/math.hpp"

namespace fullact::test {

class Rng {
 public:
  explicit Rng(uint32_t seed) : gen_(seed) {}
  float uniform(float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(gen_); }
  Vec3 vec(float lo, float hi) { return Vec3(uniform(lo, hi), uniform(lo, hi), uniform(lo, hi)); }
  // Uniformly distributed rotation (Shoemake).
  Quat quat() {
    const float u1 = uniform(0.f, 1.f), u2 = uniform(0.f, 2.f * kPi), u3 = uniform(0.f, 2.f * kPi);
    const float a = std::sqrt(1.f - u1), b = std::sqrt(u1);
    return Quat(a * std::sin(u2), a * std::cos(u2), b * std::sin(u3), b * std::cos(u3))
        .normalized();
  }
  // A desired thrust as a position controller makes it: upward with a horizontal part.
  Vec3 thrustDemand(float max_horizontal = 0.6f) {
    const float r = uniform(0.f, max_horizontal), a = uniform(-kPi, kPi);
    return Vec3(r * std::cos(a), r * std::sin(a), -uniform(0.05f, 1.f));
  }

 private:
  std::mt19937 gen_;
};

}  // namespace fullact::test
