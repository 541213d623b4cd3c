// The failure flight on the paper hexarotor's geometry: the rotors zero torque needs stopped, the
// zero-torque axis (hand-derived below), and the setpoints it gives (properties over random
// attitudes and demands).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../control_allocation/airframe_files.hpp"
#include "fullact/control_allocation/ZeroTorqueThrust.hpp"
#include "fullact/failure_flight/FailureFlight.hpp"

using namespace fullact;

namespace {

Effectiveness paperHexa() { return test::loadEffectiveness("paper_hexa.params"); }

FailureFlight flightFor(Effectiveness& eff, uint32_t failed) {
  FailureFlight ff;
  EXPECT_TRUE(eff.setFailedRotors(failed, 0.f));
  const uint32_t stop = ff.rotorsToStop(eff);
  EXPECT_TRUE(eff.setFailedRotors(failed | stop));
  ff.setEffectiveness(eff);
  return ff;
}

}  // namespace

// With rotor 0 gone, opposite rotors i and i+3 have opposite torque columns (mirrored positions,
// same axis, opposite spin), so zero torque leaves u1 = u4, u2 = u5 free and forces u3 = 0: rotor 3
// must stop. The largest zero-torque thrust is then all four at 1, along the sum of their axes,
// 2 (0.5, 0, -0.866) + 2 (-0.25, -0.433, -0.866) = (0.5, -0.866, -3.464) times CT: 16.1 deg from
// -z_B, 95.06 N of the intact airframe's 137.0 N.
TEST(ZeroTorqueThrust, PaperHexaRotorZeroDeadStopsRotorThreeAndTiltsTheAxis) {
  Effectiveness eff = paperHexa();
  EXPECT_TRUE(zeroTorqueThrust(eff).isApprox(Vec3(0.f, 0.f, -1.f), 1e-4f));  // intact: -z_B
  ASSERT_TRUE(eff.setFailedRotors(1u, 0.f));
  EXPECT_EQ(eff.uMin().head<6>().maxCoeff(), 0.f);
  Effectiveness::RotorVector u;
  const Vec3 f = zeroTorqueThrust(eff, &u) * eff.maxThrust();
  const float ct = 26.365f;
  EXPECT_NEAR(f.x(), 0.5f * ct, 0.01f);
  EXPECT_NEAR(f.y(), -0.866025f * ct, 0.01f);
  EXPECT_NEAR(f.z(), -3.464102f * ct, 0.02f);
  EXPECT_NEAR(f.norm(), 95.06f, 0.02f);
  EXPECT_NEAR(std::acos(-f.z() / f.norm()) * 57.29578f, 16.10f, 0.01f);
  EXPECT_NEAR(u(3), 0.f, 1e-5f);
  // With the idle minimum kept, rotor 3 cannot reach 0: no zero-torque thrust at all.
  ASSERT_TRUE(eff.setFailedRotors(1u));
  EXPECT_TRUE(zeroTorqueThrust(eff).isZero());
}

TEST(FailureFlight, EverySingleRotorStopsItsOppositeAndTheAxisFollowsTheSymmetry) {
  for (int k = 0; k < 6; ++k) {
    SCOPED_TRACE("rotor " + std::to_string(k));
    Effectiveness eff = paperHexa();
    const FailureFlight ff = flightFor(eff, 1u << k);
    EXPECT_EQ(eff.failedRotors(), (1u << k) | (1u << ((k + 3) % 6)));
    ASSERT_TRUE(ff.active());
    // The remaining rotors keep their idle minimum.
    EXPECT_NEAR(eff.uMin()((k + 1) % 6), 0.0225f, 1e-6f);
    EXPECT_NEAR(std::acos(-ff.axis().z()) * 57.29578f, 16.10f, 0.01f);
    EXPECT_NEAR(ff.axisThrust() * eff.maxThrust(), 95.06f, 0.02f);
    // The axis leans away from the two stopped arms: the two healthy pairs' directions (30 deg
    // apart on either side of the dead pair's normal), i.e. along -(arm k + arm k+3 normal)...
    // checked as: its horizontal part is perpendicular to the dead pair's arm.
    const float arm = (30.f + 60.f * static_cast<float>(k)) * 3.14159265f / 180.f;
    EXPECT_NEAR(ff.axis().x() * std::cos(arm) + ff.axis().y() * std::sin(arm), 0.f, 1e-4f);
  }
  // Two opposite rotors: nothing more to stop, the same axis.
  Effectiveness eff = paperHexa();
  const FailureFlight ff = flightFor(eff, 0b1001u);
  EXPECT_EQ(eff.failedRotors(), 0b1001u);
  EXPECT_TRUE(ff.active());
  EXPECT_NEAR(std::acos(-ff.axis().z()) * 57.29578f, 16.10f, 0.01f);
}

TEST(FailureFlight, OffOrIntactItStopsNothingAndStaysInactive) {
  Effectiveness eff = paperHexa();
  FailureFlight ff;
  ff.setEffectiveness(eff);
  EXPECT_FALSE(ff.active());
  EXPECT_EQ(ff.rotorsToStop(eff), 0u);
  ASSERT_TRUE(ff.setParams(FailureFlightParams{false}));
  ASSERT_TRUE(eff.setFailedRotors(1u, 0.f));
  EXPECT_EQ(ff.rotorsToStop(eff), 0u);
  ff.setEffectiveness(eff);
  EXPECT_FALSE(ff.active());
  const Vec3 r(0.3f, -0.2f, 1.f), sp(0.f, 0.f, 0.f);
  EXPECT_EQ(ff.rateSetpoint(sp, r), sp);
}

// Over random attitudes and demands: the setpoint turns n_f toward F_des about an axis
// perpendicular to both (the rotation about n_f is left alone), by at most kMaxTurn and all the
// way when the demand is within it; the thrust is the demand's component along the present axis.
TEST(FailureFlight, SetpointTurnsTheAxisOntoTheDemandAndLeavesTheHeading) {
  Effectiveness eff = paperHexa();
  const FailureFlight ff = flightFor(eff, 1u);
  ASSERT_TRUE(ff.active());
  const Vec3 n = ff.axis();
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> uni(-1.f, 1.f);
  for (int i = 0; i < 5000; ++i) {
    const Quat q = Quat(uni(rng), uni(rng), uni(rng), uni(rng)).normalized();
    const Vec3 f = Vec3(uni(rng), uni(rng), uni(rng)) * 0.6f;
    const FailureFlightSetpoint sp = ff.update(f, q);
    const Vec3 a0 = q * n, a1 = sp.q * n, fh = f.normalized();
    const float before = std::acos(std::fmin(a0.dot(fh), 1.f));
    const float after = std::acos(std::fmin(a1.dot(fh), 1.f));
    ASSERT_NEAR(before - after, std::fmin(before, FailureFlight::kMaxTurn), 2e-3f) << i;
    const Eigen::AngleAxisf turn(sp.q * q.conjugate());
    if (turn.angle() > 1e-3f) {
      ASSERT_NEAR(turn.axis().dot(a0), 0.f, 2e-3f) << i;  // no rotation about n_f
    }
    ASSERT_TRUE(sp.thrust_body.isApprox(n * std::fmax(f.dot(a0), 0.f), 1e-4f) ||
                sp.thrust_body.norm() < 1e-6f)
        << i;
    // Rate setpoint: the part about n_f is the measured rate's, the rest the setpoint's.
    const Vec3 r(uni(rng), uni(rng), uni(rng)), rs(uni(rng), uni(rng), uni(rng));
    const Vec3 out = ff.rateSetpoint(rs, r);
    ASSERT_NEAR(out.dot(n), r.dot(n), 1e-5f);
    ASSERT_TRUE((out - n * out.dot(n)).isApprox(rs - n * rs.dot(n), 1e-4f));
  }
  // No demand: the attitude is kept, no thrust.
  const FailureFlightSetpoint none = ff.update(Vec3::Zero(), Quat::Identity());
  EXPECT_TRUE(none.q.isApprox(Quat::Identity()));
  EXPECT_TRUE(none.thrust_body.isZero());
}
