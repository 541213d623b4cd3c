#include <gtest/gtest.h>

#include <random>

#include "fullact/attitude_control/AttitudeControl.hpp"

using namespace fullact;

namespace {

Quat randomQuat(std::mt19937& rng) {
  std::normal_distribution<float> n(0.f, 1.f);
  return Quat(n(rng), n(rng), n(rng), n(rng)).normalized();
}

// Ideal rigid body whose rates follow the setpoint exactly: q_dot = q * (0, w) / 2.
Quat integrate(const Quat& q, const Vec3& w, float dt) {
  const float angle = w.norm() * dt;
  if (angle < 1e-9f) return q;
  return (q * Quat(Eigen::AngleAxisf(angle, w.normalized()))).normalized();
}

}  // namespace

TEST(AttitudeControl, ZeroErrorZeroRate) {
  AttitudeControl ac;
  const Quat q = quatFromEuler(0.2f, -0.3f, 1.f);
  ASSERT_TRUE(ac.setAttitudeSetpoint(q, 0.f).ok);
  EXPECT_LT(ac.update(q).norm(), 1e-5f);
  // The sign of the quaternion does not matter.
  EXPECT_LT(ac.update(Quat(-q.coeffs())).norm(), 1e-5f);
}

TEST(AttitudeControl, HandComputedRollAndPitch) {
  AttitudeControl ac;
  ASSERT_TRUE(ac.setAttitudeSetpoint(quatFromEuler(0.1f, 0.f, 0.f), 0.f).ok);
  const Vec3 r = ac.update(Quat::Identity());
  EXPECT_NEAR(r.x(), 6.5f * 2.f * std::sin(0.05f), 1e-5f);
  EXPECT_NEAR(r.y(), 0.f, 1e-6f);
  EXPECT_NEAR(r.z(), 0.f, 1e-6f);
  ASSERT_TRUE(ac.setAttitudeSetpoint(quatFromEuler(0.f, -0.2f, 0.f), 0.f).ok);
  const Vec3 p = ac.update(Quat::Identity());
  EXPECT_NEAR(p.y(), -6.5f * 2.f * std::sin(0.1f), 1e-5f);
  EXPECT_NEAR(p.x(), 0.f, 1e-6f);
}

// A pure yaw error psi is reduced to a rotation of yaw_weight * psi, with the gain divided by the
// weight: rate = (P_yaw / w) * 2 sin(w psi / 2), about P_yaw psi for small errors (PX4 behaviour).
TEST(AttitudeControl, YawWeightOnPureYawError) {
  for (float w : {0.2f, 0.4f, 1.f}) {
    AttitudeControl ac;
    ASSERT_TRUE(ac.setProportionalGain(Vec3(6.5f, 6.5f, 2.8f), w).ok);
    ASSERT_TRUE(ac.setRateLimit(Vec3(10.f, 10.f, 10.f)).ok);
    const float psi = 0.6f;
    ASSERT_TRUE(ac.setAttitudeSetpoint(quatFromYaw(psi), 0.f).ok);
    const Vec3 r = ac.update(Quat::Identity());
    EXPECT_NEAR(r.z(), 2.8f / w * 2.f * std::sin(w * psi / 2.f), 1e-5f) << w;
    EXPECT_NEAR(r.x(), 0.f, 1e-6f);
    EXPECT_NEAR(r.y(), 0.f, 1e-6f);
  }
  // Weight zero: yaw is not corrected at all.
  AttitudeControl ac;
  ASSERT_TRUE(ac.setProportionalGain(Vec3(6.5f, 6.5f, 2.8f), 0.f).ok);
  ASSERT_TRUE(ac.setAttitudeSetpoint(quatFromYaw(0.6f), 0.f).ok);
  EXPECT_LT(ac.update(Quat::Identity()).norm(), 1e-6f);
}

// With a combined tilt and yaw error, a small yaw weight gives the tilt priority: the thrust axis
// travels along the great circle to the desired one (reduced attitude), while a weight of one (full
// quaternion control) makes it swing off that path. Yaw converges in both cases.
TEST(AttitudeControl, YawWeightGivesTiltPriority) {
  const Quat qd = quatFromEuler(0.8f, 0.f, 2.5f);
  const Vec3 z_d = qd * Vec3::UnitZ();
  const Vec3 normal = Vec3::UnitZ().cross(z_d).normalized();  // plane of the great circle
  float deviation[2];
  const float weights[2] = {0.1f, 1.f};
  for (int k = 0; k < 2; ++k) {
    AttitudeControl ac;
    ASSERT_TRUE(ac.setProportionalGain(Vec3(6.5f, 6.5f, 2.8f), weights[k]).ok);
    ASSERT_TRUE(ac.setRateLimit(Vec3(100.f, 100.f, 100.f)).ok);
    ASSERT_TRUE(ac.setAttitudeSetpoint(qd, 0.f).ok);
    Quat q = Quat::Identity();
    deviation[k] = 0.f;
    for (int step = 0; step < 10000; ++step) {  // 10 s at 1 kHz
      q = integrate(q, ac.update(q), 0.001f);
      deviation[k] = std::fmax(deviation[k], std::fabs(std::asin((q * Vec3::UnitZ()).dot(normal))));
    }
    EXPECT_LT(angleBetween(q, qd), deg2rad(0.5f)) << weights[k];
  }
  EXPECT_LT(deviation[0], deg2rad(3.f));
  EXPECT_GT(deviation[1], 3.f * deviation[0]);
}

TEST(AttitudeControl, RateLimitsHold) {
  std::mt19937 rng(4);
  AttitudeControl ac;
  const Vec3 lim(deg2rad(220.f), deg2rad(220.f), deg2rad(200.f));
  for (int k = 0; k < 5000; ++k) {
    ASSERT_TRUE(ac.setAttitudeSetpoint(randomQuat(rng), (k % 2) ? 5.f : 0.f).ok);
    const Vec3 r = ac.update(randomQuat(rng));
    ASSERT_TRUE(r.allFinite());
    for (int i = 0; i < 3; ++i) EXPECT_LE(std::fabs(r(i)), lim(i) + 1e-5f);
  }
}

TEST(AttitudeControl, YawspeedFeedForwardAboutNedDown) {
  AttitudeControl ac;
  ASSERT_TRUE(ac.setAttitudeSetpoint(Quat::Identity(), 0.5f).ok);
  EXPECT_TRUE(ac.update(Quat::Identity()).isApprox(Vec3(0.f, 0.f, 0.5f), 1e-6f));
  // Rolled: the setpoint is then also rolled so there is no error, and NED down is in body y-z.
  const Quat q = quatFromEuler(0.5f, 0.f, 0.f);
  ASSERT_TRUE(ac.setAttitudeSetpoint(q, 0.5f).ok);
  const Vec3 r = ac.update(q);
  EXPECT_NEAR(r.x(), 0.f, 1e-6f);
  EXPECT_NEAR(r.y(), 0.5f * std::sin(0.5f), 1e-5f);
  EXPECT_NEAR(r.z(), 0.5f * std::cos(0.5f), 1e-5f);
  // NaN yawspeed means none.
  ASSERT_TRUE(ac.setAttitudeSetpoint(Quat::Identity(), std::nanf("")).ok);
  EXPECT_LT(ac.update(Quat::Identity()).norm(), 1e-6f);
}

// Step responses of the closed loop on an ideal rigid body converge from any attitude, including
// upside down relative to the setpoint.
TEST(AttitudeControl, ClosedLoopConvergesFromRandomAttitudes) {
  std::mt19937 rng(9);
  AttitudeControl ac;
  for (int trial = 0; trial < 200; ++trial) {
    const Quat qd = randomQuat(rng);
    Quat q =
        (trial == 0) ? Quat(qd * Quat(Eigen::AngleAxisf(kPi, Vec3::UnitX()))) : randomQuat(rng);
    ASSERT_TRUE(ac.setAttitudeSetpoint(qd, 0.f).ok);
    for (int k = 0; k < 2500; ++k) {  // 10 s at 250 Hz
      q = integrate(q, ac.update(q), 0.004f);
    }
    EXPECT_LT(angleBetween(q, qd), deg2rad(0.5f)) << trial;
  }
}

TEST(AttitudeControl, RefusesBadInput) {
  AttitudeControl ac;
  ASSERT_TRUE(ac.setAttitudeSetpoint(quatFromEuler(0.1f, 0.f, 0.f), 0.f).ok);
  const Vec3 before = ac.update(Quat::Identity());
  EXPECT_FALSE(ac.setAttitudeSetpoint(Quat(std::nanf(""), 0.f, 0.f, 0.f), 0.f).ok);
  EXPECT_FALSE(ac.setAttitudeSetpoint(Quat(0.f, 0.f, 0.f, 0.f), 0.f).ok);
  EXPECT_FALSE(ac.setProportionalGain(Vec3(-1.f, 1.f, 1.f), 0.4f).ok);
  EXPECT_FALSE(ac.setProportionalGain(Vec3(1.f, 1.f, 1.f), 1.5f).ok);
  EXPECT_FALSE(ac.setRateLimit(Vec3(0.f, 1.f, 1.f)).ok);
  EXPECT_TRUE(ac.update(Quat::Identity()).isApprox(before));
  EXPECT_TRUE(ac.update(Quat(std::nanf(""), 0.f, 0.f, 0.f)).isZero());
  // A non-normalized setpoint is normalized.
  ASSERT_TRUE(ac.setAttitudeSetpoint(Quat(2.f * quatFromEuler(0.1f, 0.f, 0.f).coeffs()), 0.f).ok);
  EXPECT_TRUE(ac.update(Quat::Identity()).isApprox(before, 1e-5f));
}
