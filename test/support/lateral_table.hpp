// A lateral-limit table built from a function of the direction (rad, body frame) and the normal
// thrust (0..1) at each grid point, for tests that need a limit shaped like a real airframe's.
#pragma once

#include <gtest/gtest.h>

#include "fullact/lateral_limit/LateralThrustLimit.hpp"

namespace fullact::test {

template <typename F>
LateralThrustLimit tableFrom(F limit_at) {
  LateralThrustLimit::Table t{};
  for (int i = 0; i < LateralThrustLimit::kDirections; ++i) {
    const float dir = 2.f * kPi * static_cast<float>(i) / LateralThrustLimit::kDirections;
    for (int j = 0; j < LateralThrustLimit::kNormalLevels; ++j) {
      const float n = static_cast<float>(j) / (LateralThrustLimit::kNormalLevels - 1);
      t[static_cast<size_t>(i)][static_cast<size_t>(j)] = limit_at(dir, n);
    }
  }
  LateralThrustLimit l;
  EXPECT_TRUE(l.setTable(t).ok);
  return l;
}

}  // namespace fullact::test
