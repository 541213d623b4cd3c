// Attainable thrust at zero torque (exact LP) against docs/design.md's reference figures and
// against the allocator.
#include <gtest/gtest.h>

#include <random>

#include "airframe_files.hpp"
#include "fullact/control_allocation/AttainableThrust.hpp"
#include "fullact/control_allocation/ControlAllocator.hpp"

using namespace fullact;

namespace {
constexpr float kWeightN = 72.83f;  // paper hexa hover weight
}

TEST(AttainableThrust, PaperHexaMatchesDesignNumbers) {
  const Effectiveness eff = test::loadEffectiveness("paper_hexa.params");
  const float fmax = eff.maxThrust();
  EXPECT_NEAR(fmax, 137.0f, 0.01f * 137.0f);
  EXPECT_NEAR(attainableNormalThrust(eff) * fmax, 137.0f, 0.01f * 137.0f);

  const float normal = kWeightN / fmax;
  float lo = 1e9f;
  float hi = 0.f;
  float lo_dir = 0.f;
  for (int k = 0; k < 720; ++k) {
    const float dir = deg2rad(0.5f * static_cast<float>(k));
    const float v = attainableLateralThrust(eff, dir, normal) * fmax;
    if (v < lo) {
      lo = v;
      lo_dir = dir;
    }
    hi = v > hi ? v : hi;
  }
  std::printf("paper hexa at %.2f N normal: lateral max %.3f N .. %.3f N (min at %.1f deg)\n",
              static_cast<double>(kWeightN), static_cast<double>(lo), static_cast<double>(hi),
              static_cast<double>(rad2deg(lo_dir)));
  EXPECT_NEAR(lo, 18.52f, 0.01f * 18.52f);
  // With the authors' sideward sense the worst directions are 0, 120 and 240 deg
  // (docs/allocation.md: the opposite sense gives the same cross-section turned by 180 deg, worst
  // at 60, 180, 300 deg).
  for (float worst : {0.f, 120.f, 240.f}) {
    EXPECT_NEAR(attainableLateralThrust(eff, deg2rad(worst), normal) * fmax, lo, 1e-3f * lo)
        << worst;
    EXPECT_GT(attainableLateralThrust(eff, deg2rad(worst + 60.f), normal) * fmax, 1.05f * lo)
        << worst + 60.f;
  }
  // The reference figure 21.39 N is the value along the arms (30 deg from a worst direction). The
  // exact cross-section is a polygon whose long edges face the worst directions, so the radial
  // limit along an edge is h / cos(angle from its normal) and peaks at the vertices, 34 deg from
  // it.
  for (float arm : {30.f, 90.f, 150.f, 210.f, 270.f, 330.f}) {
    EXPECT_NEAR(attainableLateralThrust(eff, deg2rad(arm), normal) * fmax, 21.39f, 0.01f * 21.39f);
  }
  for (float off : {-30.f, -20.f, -10.f, 0.f, 10.f, 20.f, 30.f}) {
    const float v = attainableLateralThrust(eff, lo_dir + deg2rad(off), normal) * fmax;
    EXPECT_NEAR(v * std::cos(deg2rad(off)), lo, 1e-3f * lo) << off;
  }
  EXPECT_NEAR(hi, lo / std::cos(deg2rad(34.f)), 0.01f * hi);
  // Three-fold symmetry: the worst direction repeats every 120 deg.
  for (int k = 1; k < 3; ++k) {
    const float v =
        attainableLateralThrust(eff, lo_dir + deg2rad(120.f * static_cast<float>(k)), normal) *
        fmax;
    EXPECT_NEAR(v, lo, 1e-3f * lo);
  }
}

// The LP limit is the edge of what the allocator can reproduce exactly: just inside is attainable
// with zero torque, just outside is not.
TEST(AttainableThrust, LimitIsTheEdgeOfTheAllocatorsFeasibleSet) {
  for (const char* file : {"paper_hexa.params", "hexa_x_tilt.params", "omni_octo.params"}) {
    const Effectiveness eff = test::loadEffectiveness(file);
    ControlAllocator alloc;
    ASSERT_TRUE(alloc.setEffectiveness(eff));
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> dir_d(-kPi, kPi);
    std::uniform_real_distribution<float> normal_d(0.1f, 0.9f);
    int checked = 0;
    for (int k = 0; k < 300; ++k) {
      const float dir = dir_d(rng);
      const float normal = normal_d(rng);
      const float lim = attainableLateralThrust(eff, dir, normal);
      if (lim < 1e-3f) {
        continue;
      }
      ++checked;
      const Vec3 in(0.995f * lim * std::cos(dir), 0.995f * lim * std::sin(dir), -normal);
      const AllocationOutput a = alloc.allocate(Vec3::Zero(), in);
      EXPECT_FALSE(a.saturated) << file << " dir " << dir << " normal " << normal << " err "
                                << a.unallocated_torque.transpose() << " / "
                                << a.unallocated_thrust.transpose() << " it " << a.iterations;
      const Vec3 out(1.02f * lim * std::cos(dir), 1.02f * lim * std::sin(dir), -normal);
      const AllocationOutput b = alloc.allocate(Vec3::Zero(), out);
      EXPECT_TRUE(b.saturated) << file << " dir " << dir << " normal " << normal;
      // Lateral gives way first: torque and normal thrust are still exact.
      EXPECT_LT(b.unallocated_torque.cwiseAbs().maxCoeff(), 1e-5f);
      EXPECT_NEAR(b.thrust_achieved.z(), -normal, 1e-5f);
    }
    EXPECT_GT(checked, 100) << file;
  }
}

TEST(AttainableThrust, TableMatchesDirectLpAndInterpolates) {
  const Effectiveness eff = test::loadEffectiveness("paper_hexa.params");
  LateralThrustLimit lim;
  ASSERT_TRUE(computeLateralThrustLimit(eff, lim));
  ASSERT_TRUE(lim.isTable());
  // Grid points equal the LP; the table is 0 where the normal thrust itself is unattainable (0 and
  // full thrust: the idle command makes zero normal thrust impossible, full thrust leaves no
  // margin).
  EXPECT_FLOAT_EQ(lim.maxLateral(0.f, 0.f), 0.f);
  EXPECT_NEAR(lim.maxLateral(0.f, 1.f), 0.f, 1e-4f);
  // The entries are stored as 16-bit steps: this airframe's (all below 0.5) are 2^-17 apart, and a
  // stored entry is within one step of the LP (half a step, plus the rounding of entries stored
  // before the step last grew), with 1e-6 for the two LPs' own rounding.
  EXPECT_LE(lim.resolution(), 1.f / 131072.f);
  const float tol = lim.resolution() + 1e-6f;
  for (int i = 0; i < LateralThrustLimit::kDirections; i += 7) {
    for (int j = 1; j < LateralThrustLimit::kNormalLevels; j += 3) {
      const float dir = 2.f * kPi * static_cast<float>(i) / LateralThrustLimit::kDirections;
      const float n = static_cast<float>(j) / (LateralThrustLimit::kNormalLevels - 1);
      EXPECT_NEAR(lim.entry(i, j), attainableLateralThrust(eff, dir, n), tol);
    }
  }
  // Between grid points. In direction the radial limit is convex along a polygon edge, so linear
  // interpolation overestimates it only slightly (< 0.5 %) and underestimates near a vertex, whose
  // peak falls between two grid directions (conservative, < 5 %). In normal thrust the limit is
  // concave (a polytope section), so interpolation there is conservative too.
  const float normal = kWeightN / eff.maxThrust();
  for (int k = 0; k < 3600; k += 7) {
    const float dir = deg2rad(0.1f * static_cast<float>(k));
    const float exact = attainableLateralThrust(eff, dir, normal);
    const float table = lim.maxLateral(dir, normal);
    EXPECT_LT(table, 1.005f * exact) << k;
    EXPECT_GT(table, 0.95f * exact) << k;
  }
}

TEST(AttainableThrust, UnderactuatedAirframesHaveNoLateralThrust) {
  for (const char* file : {"hexa_x.params", "quad_x.params", "quad_tilt.params"}) {
    const Effectiveness eff = test::loadEffectiveness(file);
    EXPECT_FALSE(eff.fullyActuated()) << file;
    LateralThrustLimit lim;
    ASSERT_TRUE(computeLateralThrustLimit(eff, lim));
    for (int i = 0; i < LateralThrustLimit::kDirections; ++i) {
      for (int j = 0; j < LateralThrustLimit::kNormalLevels; ++j) {
        EXPECT_EQ(lim.entry(i, j), 0.f) << file;
      }
    }
  }
}

TEST(AttainableThrust, InvalidInputIsRefused) {
  Effectiveness none;
  LateralThrustLimit lim;
  ASSERT_TRUE(lim.setConstant(0.3f));
  EXPECT_FALSE(computeLateralThrustLimit(none, lim));
  EXPECT_FALSE(lim.isTable());
  EXPECT_FLOAT_EQ(lim.constant(), 0.3f);
  const Effectiveness eff = test::loadEffectiveness("paper_hexa.params");
  EXPECT_EQ(attainableLateralThrust(eff, std::nanf(""), 0.5f), 0.f);
  EXPECT_EQ(attainableLateralThrust(eff, 0.f, std::nanf("")), 0.f);
  EXPECT_EQ(attainableLateralThrust(eff, 0.f, 5.f), 0.f);  // beyond the maximum normal thrust
}
