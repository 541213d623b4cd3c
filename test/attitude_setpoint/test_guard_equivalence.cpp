// The feasibility guard looks the lateral limit up only where its decision needs it, with the
// demand's direction located once, and takes theta - mu with one atan2 (the angle-difference
// identities) and the turn's half angle without re-computing theta unless it caps the turn. This is
// the guard as it was before (every look-up made, atan2 - asin, AngleAxis), kept as the reference:
// on long random sequences of demands, holding thrusts and accelerations, the engagement decisions
// must be the same and the setpoint within float rounding of the angle (1e-5 here, where the
// reference itself rounds to a few 1e-7 rad), the deviation too.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "fullact/attitude_setpoint/AttitudeSetpointGenerator.hpp"
#include "support/lateral_table.hpp"

using namespace fullact;

namespace {

float refLateralUse(const LateralThrustLimit* limit, const Vec3& fb) {
  const Vec2 lat(fb.x(), fb.y());
  const float l = limit == nullptr ? 0.f : limit->maxLateral(lat, -fb.z());
  const float n = lat.norm();
  if (!(fb.z() <= 0.f)) {
    return 2.f;
  }
  return n <= 1e-7f ? 0.f : (l > 0.f ? n / l : 2.f);
}

struct RefGuard {
  float angle{0.f};
  Vec3 axis{1.f, 0.f, 0.f};
  bool engaged{false};

  Quat apply(const LateralThrustLimit* limit, float switch_rate, const Quat& q_p,
             const AttitudeSetpointInput& in, float* deviation) {
    const Vec3& f_ned = in.thrust_ned;
    const Vec3& f_hold = in.thrust_hold_ned.allFinite() ? in.thrust_hold_ned : f_ned;
    const float use = refLateralUse(limit, q_p.conjugate() * f_hold);
    const bool beyond = refLateralUse(limit, q_p.conjugate() * f_ned) > 1.f + 1e-5f;
    const Vec2 demand_xy(f_ned.x(), f_ned.y());
    const float d_n = demand_xy.norm();
    const bool carried = beyond && d_n > 1e-6f && in.acceleration_ned.allFinite() &&
                         in.acceleration_ned.head<2>().dot(demand_xy) / d_n < -0.3f;
    engaged = use > 0.7f || carried || (engaged && (use > 0.5f || beyond));
    const float f = f_ned.norm();
    const Vec3 t_p = q_p * Vec3(0.f, 0.f, -1.f);
    const Vec3 c = t_p.cross(f_ned);
    const float c_n = c.norm();
    float want = 0.f;
    if (engaged && f > 1e-6f) {
      const Vec3 fb = q_p.conjugate() * f_ned;
      if (limit == nullptr || !limit->admits(fb)) {
        float sin_mu = 0.f;
        if (limit != nullptr) {
          const Vec2 lat(fb.x(), fb.y());
          const float l0 = std::fmin(limit->maxLateral(lat, f), f);
          sin_mu = std::fmin(limit->maxLateral(lat, std::sqrt(f * f - l0 * l0)) / f, 1.f);
        }
        want = std::fmax(std::atan2(c_n, t_p.dot(f_ned)) - std::asin(sin_mu), 0.f);
      }
    }
    if (c_n > 1e-6f * f) {
      axis = c / c_n;
    }
    const float step = switch_rate * in.dt;
    angle = clampf(want, angle - step, angle + step);
    if (!(angle > 0.f)) {
      angle = 0.f;
      *deviation = 0.f;
      return q_p;
    }
    // (A zero demand has no direction to cap at; atan2(0, -0) would be pi, atan2(0, +0) zero.)
    const float a = f > 1e-6f ? std::fmin(angle, std::atan2(c_n, t_p.dot(f_ned))) : angle;
    *deviation = a;
    return (Quat(Eigen::AngleAxisf(a, axis)) * q_p).normalized();
  }
};

// A table with the shape of a tilted hexarotor's: a few lobes in direction, largest at mid thrust.
LateralThrustLimit lobedTable() {
  return test::tableFrom([](float dir, float n) {
    return std::fmax((0.2f + 0.06f * std::cos(3.f * dir)) * 4.f * n * (1.f - n), 0.f);
  });
}

}  // namespace

TEST(FeasibilityGuard, CheaperLookupsGiveTheSameSetpoints) {
  const LateralThrustLimit table = lobedTable();
  LateralThrustLimit constant;
  ASSERT_TRUE(constant.setConstant(0.12f).ok);
  const LateralThrustLimit* limits[] = {&table, &constant, nullptr};
  const AttitudeStrategy strategies[] = {AttitudeStrategy::ZeroTilt, AttitudeStrategy::FixedTilt,
                                         AttitudeStrategy::FixedAttitude,
                                         AttitudeStrategy::FullPose};
  std::mt19937 g(21u);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  int compared = 0;
  int engaged = 0;
  float worst = 0.f;
  for (const LateralThrustLimit* limit : limits) {
    for (AttitudeStrategy s : strategies) {
      AttitudeSetpointParams p;
      p.strategy = s;
      p.tilt_angle = 0.25f;
      p.tilt_direction = 0.7f;
      p.roll = 0.2f;
      p.pitch = -0.15f;
      p.switch_rate = 0.5f;
      AttitudeSetpointGenerator gen;
      ASSERT_TRUE(gen.setParams(p).ok);
      gen.setLateralLimit(limit);
      RefGuard ref;
      Vec3 demand(0.f, 0.f, -0.5f);
      Quat pose = Quat::Identity();
      for (int k = 0; k < 5000; ++k) {
        // A random walk of the demand (now and then a jump, a downward or zero demand), the
        // holding thrust given or not, the acceleration given or not.
        demand += Vec3(0.03f * u(g), 0.03f * u(g), 0.02f * u(g));
        demand = demand.cwiseMax(Vec3(-0.3f, -0.3f, -0.95f)).cwiseMin(Vec3(0.3f, 0.3f, 0.1f));
        if (k % 211 == 0) demand = Vec3(0.3f * u(g), 0.3f * u(g), -0.5f + 0.4f * u(g));
        AttitudeSetpointInput in;
        in.thrust_ned = k % 499 == 0 ? Vec3(0.f, 0.f, 0.f) : demand;
        if (k % 3 != 0) {
          in.thrust_hold_ned = Vec3(0.1f * u(g), 0.1f * u(g), -0.45f + 0.05f * u(g));
        }
        if (k % 2 == 0) {
          in.acceleration_ned = Vec3(2.f * u(g), 2.f * u(g), u(g));
        }
        in.yaw = 3.f * u(g);
        pose = (pose * Quat(Eigen::AngleAxisf(0.05f * u(g), Vec3(u(g), u(g), u(g)).normalized())))
                   .normalized();
        in.q_pose = pose;
        in.q_current = pose;
        in.dt = 0.004f;
        const AttitudeSetpoint out = gen.update(in);
        uint16_t flags = 0;
        const Quat q_p = AttitudeSetpointGenerator::target(p, in, limit, &flags);
        float deviation = 0.f;
        const Quat q_ref = ref.apply(limit, p.switch_rate, q_p, in, &deviation);
        ASSERT_LT((out.q.coeffs() - q_ref.coeffs()).cwiseAbs().maxCoeff(), 1e-5f) << k;
        ASSERT_NEAR(out.guard_deviation, deviation, 1e-5f) << k;
        // (a deviation that is 0 on one side may be a rounding above 0 on the other)
        if (ref.engaged || deviation > 1e-5f) {
          ASSERT_TRUE((out.flags & kAttGuardActive) != 0) << k;
        } else if (out.guard_deviation <= 0.f && deviation <= 0.f) {
          ASSERT_TRUE((out.flags & kAttGuardActive) == 0) << k;
        }
        worst = std::max(worst, (out.q.coeffs() - q_ref.coeffs()).cwiseAbs().maxCoeff());
        engaged += ref.engaged ? 1 : 0;
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 3 * 4 * 5000);
  // Both sides of the decision are exercised.
  EXPECT_GT(engaged, compared / 10);
  EXPECT_GT(compared - engaged, 1000);  // (without a limit the guard is always engaged)
  RecordProperty("worst_quaternion_difference", std::to_string(worst));
}
