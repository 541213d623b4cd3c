#include <gtest/gtest.h>

#include <random>

#include "fullact/rate_control/RateControl.hpp"

using namespace fullact;

TEST(RateControl, HandComputedOutput) {
  RateControl rc;
  ASSERT_TRUE(rc.setFeedForwardGain(Vec3(0.1f, 0.f, 0.2f)).ok);
  const Vec3 rate(0.1f, -0.2f, 0.f);
  const Vec3 sp(1.f, 0.f, -0.5f);
  const Vec3 acc(2.f, 0.f, 1.f);
  const Vec3 t = rc.update(rate, sp, acc, 0.001f, false);
  // P (err) + I (0 at first call) - D acc + FF sp.
  EXPECT_NEAR(t.x(), 0.15f * 0.9f - 0.003f * 2.f + 0.1f * 1.f, 1e-6f);
  EXPECT_NEAR(t.y(), 0.15f * 0.2f, 1e-6f);
  EXPECT_NEAR(t.z(), 0.2f * -0.5f + 0.2f * -0.5f, 1e-6f);
  // Integral after one step: I err dt times the fade factor 1 - (err / 400 deg/s)^2.
  const float f = 1.f - std::pow(0.9f / deg2rad(400.f), 2.f);
  EXPECT_NEAR(rc.integral().x(), 0.2f * 0.9f * 0.001f * f, 1e-8f);
}

TEST(RateControl, IntegratorLimitHolds) {
  RateControl rc;
  ASSERT_TRUE(rc.setIntegratorLimit(Vec3(0.1f, 0.2f, 0.3f)).ok);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> d(-3.f, 3.f);
  for (int k = 0; k < 20000; ++k) {
    rc.update(Vec3::Zero(), Vec3(d(rng), d(rng), d(rng)) + Vec3(1.f, -1.f, 1.f), Vec3::Zero(),
              0.01f, false);
    EXPECT_LE(std::fabs(rc.integral().x()), 0.1f);
    EXPECT_LE(std::fabs(rc.integral().y()), 0.2f);
    EXPECT_LE(std::fabs(rc.integral().z()), 0.3f);
  }
  // The bias drove each axis to its limit.
  EXPECT_NEAR(rc.integral().x(), 0.1f, 0.02f);
  EXPECT_NEAR(rc.integral().y(), -0.2f, 0.02f);
  // Lowering the limit clamps the stored integral at once.
  ASSERT_TRUE(rc.setIntegratorLimit(Vec3(0.05f, 0.05f, 0.05f)).ok);
  EXPECT_LE(rc.integral().cwiseAbs().maxCoeff(), 0.05f);
}

TEST(RateControl, IntegratorFadesForLargeErrors) {
  RateControl rc;
  rc.update(Vec3::Zero(), Vec3(deg2rad(400.f), deg2rad(500.f), 0.f), Vec3::Zero(), 0.01f, false);
  EXPECT_EQ(rc.integral().x(), 0.f);
  EXPECT_EQ(rc.integral().y(), 0.f);
}

TEST(RateControl, SaturationAntiWindup) {
  RateControl rc;
  TorqueSaturation sat;
  sat.positive = 1u << 0;  // roll cannot go further positive
  sat.negative = 1u << 2;  // yaw cannot go further negative
  rc.setSaturationStatus(sat);
  for (int k = 0; k < 100; ++k) {
    rc.update(Vec3::Zero(), Vec3(1.f, 1.f, -1.f), Vec3::Zero(), 0.01f, false);
  }
  EXPECT_EQ(rc.integral().x(), 0.f);
  EXPECT_GT(rc.integral().y(), 0.f);  // not saturated: integrates
  EXPECT_EQ(rc.integral().z(), 0.f);
  // Errors pointing out of the saturation still integrate.
  rc.update(Vec3::Zero(), Vec3(-1.f, 0.f, 1.f), Vec3::Zero(), 0.01f, false);
  EXPECT_LT(rc.integral().x(), 0.f);
  EXPECT_GT(rc.integral().z(), 0.f);
}

TEST(RateControl, LandedFreezesIntegrator) {
  RateControl rc;
  rc.update(Vec3::Zero(), Vec3(1.f, 1.f, 1.f), Vec3::Zero(), 0.01f, true);
  EXPECT_TRUE(rc.integral().isZero());
}

TEST(RateControl, NonFiniteInputGivesZero) {
  RateControl rc;
  rc.update(Vec3::Zero(), Vec3(1.f, 0.f, 0.f), Vec3::Zero(), 0.01f, false);
  const Vec3 i0 = rc.integral();
  const float nan = std::nanf("");
  EXPECT_TRUE(rc.update(Vec3(nan, 0.f, 0.f), Vec3::Zero(), Vec3::Zero(), 0.01f, false).isZero());
  EXPECT_TRUE(rc.update(Vec3::Zero(), Vec3(0.f, nan, 0.f), Vec3::Zero(), 0.01f, false).isZero());
  EXPECT_TRUE(rc.update(Vec3::Zero(), Vec3::Zero(), Vec3(0.f, 0.f, nan), 0.01f, false).isZero());
  EXPECT_TRUE(rc.update(Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), nan, false).isZero());
  EXPECT_EQ(rc.integral(), i0);
}

TEST(RateControl, SettersRefuseBadValues) {
  RateControl rc;
  EXPECT_FALSE(rc.setPidGains(Vec3(-0.1f, 0.f, 0.f), Vec3::Zero(), Vec3::Zero()).ok);
  EXPECT_FALSE(rc.setPidGains(Vec3::Zero(), Vec3(std::nanf(""), 0.f, 0.f), Vec3::Zero()).ok);
  EXPECT_FALSE(rc.setIntegratorLimit(Vec3(-1.f, 0.f, 0.f)).ok);
  EXPECT_FALSE(rc.setFeedForwardGain(Vec3(INFINITY, 0.f, 0.f)).ok);
  // Default gains still in force.
  EXPECT_NEAR(rc.update(Vec3::Zero(), Vec3(1.f, 1.f, 1.f), Vec3::Zero(), 0.f, false).z(), 0.2f,
              1e-6f);
}

// Rate step on the paper hexarotor's rigid body (inertia diag(0.167, 0.167, 0.288) kg m^2;
// normalized torque 1 = 158.2 N * 0.4 m) with a constant disturbance torque: the rates converge to
// the setpoint, the integrator removes the steady error.
TEST(RateControl, ClosedLoopStepWithDisturbance) {
  const Vec3 inertia(0.16729f, 0.16729f, 0.28793f);
  const float torque_unit = 6.f * 26.365f * 0.4f;  // N m per unit normalized torque
  const Vec3 disturbance(0.8f, -0.5f, 0.6f);       // N m, within the integrator limit
  RateControl rc;
  Vec3 w = Vec3::Zero();
  Vec3 w_dot = Vec3::Zero();
  const Vec3 sp(1.f, -0.5f, 0.3f);
  const float dt = 0.001f;
  // The D term acts on the angular acceleration low-pass filtered at 30 Hz, as PX4 does (its D gain
  // on this airframe exceeds the inertia in normalized units, so the raw one-step-old value would
  // be unstable).
  const float alpha = dt / (dt + 1.f / (2.f * kPi * 30.f));
  Vec3 w_dot_f = Vec3::Zero();
  for (int k = 0; k < 20000; ++k) {  // 20 s
    const Vec3 tau = rc.update(w, sp, w_dot_f, dt, false) * torque_unit + disturbance;
    const Vec3 Jw = inertia.cwiseProduct(w);
    w_dot = (tau - w.cross(Jw)).cwiseQuotient(inertia);
    w += w_dot * dt;
    w_dot_f += alpha * (w_dot - w_dot_f);
  }
  EXPECT_LT((w - sp).norm(), 2e-3f);
  // The integrator carries the disturbance (plus the gyroscopic torque of the final rates).
  const Vec3 gyro = w.cross(inertia.cwiseProduct(w));
  EXPECT_TRUE(rc.integral().isApprox((-disturbance + gyro) / torque_unit, 0.05f));
}
