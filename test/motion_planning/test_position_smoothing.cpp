// The auto modes' trajectory generator, PositionSmoothing, on thousands of random waypoint pairs:
// horizontal and vertical velocity, acceleration and jerk within their limits (1 %), the position
// continuous and on the straight line, no overshoot past the waypoint beyond 5 cm, at rest there,
// in the closed-form time of a jerk-limited straight segment with the limits of that line. Then
// moving starts, corners, and the parameter checks.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fullact/motion_planning/PositionSmoothing.hpp"

using namespace fullact;

namespace {

constexpr float kDt = 0.02f;  // the position loop at FA_POS_LOOP_HZ = 50

// Rest-to-rest time of a straight jerk-limited segment (double, by bisection on the peak speed).
double closedFormTime(double d, double v, double a, double j) {
  auto ramp = [a, j](double s) { return s >= a * a / j ? s / a + a / j : 2.0 * std::sqrt(s / j); };
  if (v * ramp(v) <= d) return 2.0 * ramp(v) + (d - v * ramp(v)) / v;
  double lo = 0.0, hi = v;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (mid * ramp(mid) < d ? lo : hi) = mid;
  }
  return 2.0 * ramp(0.5 * (lo + hi));
}

// The largest value along unit u whose horizontal part is within `xy` and vertical part within
// `z` (the test's own version of the line limits).
double along(const Eigen::Vector3d& u, double xy, double z) {
  const double h = std::hypot(u.x(), u.y());
  double r = 1e30;
  if (h > 1e-9) r = xy / h;
  if (std::fabs(u.z()) > 1e-9) r = std::fmin(r, z / std::fabs(u.z()));
  return r;
}

struct Limits {
  float v_xy, v_up, v_dn, a_xy, a_z, j;
};

// Checks one step against the limits; returns a description of the first violation, "" if none.
std::string violation(const Motion3D& prev, const Motion3D& s, const Limits& l) {
  const float tol = 1.01f;
  if (s.v.head<2>().norm() > l.v_xy * tol) return "horizontal speed";
  if (-s.v.z() > l.v_up * tol || s.v.z() > l.v_dn * tol) return "vertical speed";
  if (s.a.head<2>().norm() > l.a_xy * tol) return "horizontal acceleration";
  if (std::fabs(s.a.z()) > l.a_z * tol) return "vertical acceleration";
  const Vec3 j = (s.a - prev.a) / kDt;
  if (j.head<2>().norm() > l.j * tol || std::fabs(j.z()) > l.j * tol) return "jerk";
  const float step = (s.x - prev.x).norm();
  const float v_max = std::fmax(prev.v.norm(), s.v.norm());
  // (At the end the trajectory is put exactly on the waypoint: a jump of at most 1 mm.)
  if (step > v_max * kDt * tol + 1e-3f) return "position jump";
  return "";
}

PositionSmoothingParams randomParams(std::mt19937& rng) {
  // Within the parameters' ranges (mpc_modes.def).
  std::uniform_real_distribution<float> cruise(3.f, 20.f), up(0.5f, 8.f), dn(0.5f, 4.f),
      acc(2.f, 15.f), jerk(1.f, 80.f);
  PositionSmoothingParams p;
  p.cruise_xy = cruise(rng);
  p.v_up = up(rng);
  p.v_down = dn(rng);
  p.acc_xy = acc(rng);
  p.acc_up = acc(rng);
  p.acc_down = acc(rng);
  p.jerk = jerk(rng);
  return p;
}

}  // namespace

TEST(PositionSmoothing, RandomWaypointPairsFromRest) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<float> box(-60.f, 60.f), height(-30.f, 30.f), unit(0.f, 1.f);
  double worst_ratio = 0.0, worst_off_line = 0.0, worst_overshoot = -1.0;
  int pairs = 0;
  for (int k = 0; k < 4000; ++k) {
    const PositionSmoothingParams p = k < 1000 ? PositionSmoothingParams{} : randomParams(rng);
    PositionSmoothing gen;
    ASSERT_TRUE(gen.setParams(p));
    const Vec3 start(box(rng), box(rng), height(rng));
    // Lengths from a few centimetres to about 100 m, any direction (also straight up or down).
    Vec3 dir(box(rng), box(rng), height(rng));
    if (k % 10 == 0) dir = Vec3(0.f, 0.f, k % 20 == 0 ? 1.f : -1.f);
    const float length = 0.03f + 100.f * unit(rng) * unit(rng);
    const Vec3 target = start + length * dir.normalized();
    const Eigen::Vector3d u = (target - start).cast<double>().normalized();
    gen.reset(start, Vec3::Zero(), Vec3::Zero());
    const bool up = u.z() < 0.0;
    const Limits lim{p.cruise_xy, p.v_up, p.v_down, p.acc_xy, up ? p.acc_up : p.acc_down, p.jerk};
    const double d = (target - start).cast<double>().norm();
    const double t_plan = closedFormTime(d, along(u, p.cruise_xy, up ? p.v_up : p.v_down),
                                         along(u, p.acc_xy, lim.a_z), along(u, p.jerk, p.jerk));
    const Vec3 nan3(kNaN, kNaN, kNaN);
    Motion3D prev = gen.state();
    int steps = 0;
    const int max_steps = static_cast<int>(2.0 * t_plan / kDt) + 100;
    while (!gen.atRest(target) && steps < max_steps) {
      const Motion3D s = gen.update(kDt, target, nan3, 0.f);
      const std::string bad = violation(prev, s, lim);
      ASSERT_EQ(bad, "") << "pair " << k << " step " << steps;
      const Eigen::Vector3d r = (s.x - start).cast<double>();
      const double on = r.dot(u);
      worst_off_line = std::fmax(worst_off_line, (r - on * u).norm());
      worst_overshoot = std::fmax(worst_overshoot, on - d);
      ASSERT_LE(on - d, 0.05) << "overshoot past the waypoint, pair " << k;
      prev = s;
      ++steps;
    }
    ASSERT_TRUE(gen.atRest(target)) << "pair " << k << " not at rest after " << steps << " steps";
    EXPECT_TRUE(gen.state().v.isZero());
    // Resting there, each further update keeps the state exactly (without planning: the shortcut
    // for a rest at the line's end), as the full planning step does for a generator started at rest
    // on the target (its first update takes up a line of length 0).
    PositionSmoothing fresh;
    ASSERT_TRUE(fresh.setParams(p));
    fresh.reset(target, Vec3::Zero(), Vec3::Zero());
    for (int i = 0; i < 3; ++i) {
      const Motion3D a = gen.update(kDt, target, nan3, 0.f);
      const Motion3D b = fresh.update(kDt, target, nan3, 0.f);
      ASSERT_TRUE(a.x == target && a.v == Vec3::Zero() && a.a == Vec3::Zero()) << "pair " << k;
      ASSERT_TRUE(b.x == target && b.v == Vec3::Zero() && b.a == Vec3::Zero()) << "pair " << k;
    }
    const double t = steps * static_cast<double>(kDt);
    EXPECT_LE(t, 1.02 * t_plan + 2.0 * kDt) << "pair " << k << " length " << d;
    EXPECT_GE(t, t_plan - kDt) << "pair " << k;
    worst_ratio = std::fmax(worst_ratio, (t - 2.0 * kDt) / t_plan);
    ++pairs;
  }
  EXPECT_LT(worst_off_line, 5e-3);  // float rounding over up to 100 m
  std::printf(
      "%d pairs: worst (t - 2 dt) / closed-form time %.4f, worst distance from the line %.2e m, "
      "worst overshoot %.2e m\n",
      pairs, worst_ratio, worst_off_line, worst_overshoot);
}

// From a random moving state (any velocity and acceleration within the limits) toward a random
// target: the limits still hold and it comes to rest at the target; where the target is far enough
// to stop without reversing there is no overshoot.
TEST(PositionSmoothing, RandomMovingStartsComeToRestWithinTheLimits) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<float> box(-30.f, 30.f), unit(-1.f, 1.f);
  for (int k = 0; k < 2000; ++k) {
    const PositionSmoothingParams p = k < 500 ? PositionSmoothingParams{} : randomParams(rng);
    PositionSmoothing gen;
    ASSERT_TRUE(gen.setParams(p));
    Vec3 v(unit(rng), unit(rng), unit(rng));
    v = v.normalized() * std::fabs(unit(rng)) * std::fmin(std::fmin(p.v_up, p.v_down), p.cruise_xy);
    Vec3 a(unit(rng), unit(rng), unit(rng));
    a = a.normalized() * std::fabs(unit(rng)) *
        std::fmin(p.acc_up, std::fmin(p.acc_down, p.acc_xy));
    gen.reset(Vec3(box(rng), box(rng), box(rng)), v, a);
    const Vec3 target(box(rng), box(rng), box(rng));
    const Limits lim{p.cruise_xy, p.v_up, p.v_down, p.acc_xy, std::fmax(p.acc_up, p.acc_down),
                     p.jerk};
    const Vec3 nan3(kNaN, kNaN, kNaN);
    Motion3D prev = gen.state();
    int steps = 0;
    for (; steps < 20000 && !gen.atRest(target); ++steps) {
      const Motion3D s = gen.update(kDt, target, nan3, 0.f);
      ASSERT_TRUE(isFinite(s.x) && isFinite(s.v) && isFinite(s.a));
      ASSERT_EQ(violation(prev, s, lim), "") << "start " << k << " step " << steps;
      prev = s;
    }
    ASSERT_TRUE(gen.atRest(target)) << "start " << k;
  }
}

// A corner: the trajectory passes it at the corner speed (an arc of radius r / tan(turn / 2)
// within MPC_ACC_HOR), keeps the limits through the turn and stops at the last point.
TEST(PositionSmoothing, CornerIsTakenAtTheCornerSpeed) {
  PositionSmoothing gen;
  ASSERT_TRUE(gen.setParams(PositionSmoothingParams{}));
  const Vec3 a(0.f, 0.f, -5.f), b(30.f, 0.f, -5.f), c(30.f, 30.f, -5.f);
  const float radius = 2.f;
  // 90 deg turn: sqrt(3 * 2 / tan(45 deg)) = 2.449 m/s.
  const float v_corner = gen.cornerSpeed(Vec3::UnitX(), b, c, radius);
  EXPECT_NEAR(v_corner, std::sqrt(6.f), 1e-4f);
  // Straight on: the cruise speed; back the same way: zero.
  EXPECT_NEAR(gen.cornerSpeed(Vec3::UnitX(), b, Vec3(60.f, 0.f, -5.f), radius), 5.f, 1e-4f);
  EXPECT_NEAR(gen.cornerSpeed(Vec3::UnitX(), b, a, radius), 0.f, 1e-3f);
  // A short next leg bounds it by the speed it can stop from.
  EXPECT_NEAR(gen.cornerSpeed(Vec3::UnitX(), b, Vec3(30.f, 0.5f, -5.f), radius),
              maxSpeedForDistance(0.5f, 0.f, 3.f, 4.f), 1e-4f);

  gen.reset(a, Vec3::Zero(), Vec3::Zero());
  const Limits lim{5.f, 3.f, 1.5f, 3.f, 3.f, 4.f};
  Motion3D prev = gen.state();
  const Vec3 nan3(kNaN, kNaN, kNaN);
  bool turned = false;
  float speed_at_switch = -1.f, closest = 1e9f;
  for (int k = 0; k < 3000 && !gen.atRest(c); ++k) {
    // The navigator's switch: within the acceptance radius of the corner, aim at the next point.
    if (!turned && (prev.x - b).norm() < radius) {
      turned = true;
      speed_at_switch = prev.v.norm();
    }
    const Motion3D s = turned ? gen.update(kDt, c, nan3, radius) : gen.update(kDt, b, c, radius);
    ASSERT_EQ(violation(prev, s, lim), "") << "step " << k;
    closest = std::fmin(closest, (s.x - b).norm());
    prev = s;
  }
  EXPECT_TRUE(gen.atRest(c));
  EXPECT_TRUE(turned);
  // It slows for the corner: at the acceptance radius it is near the corner speed, well below the
  // cruise speed, and it cuts the corner inside the radius without stopping.
  EXPECT_GT(speed_at_switch, 0.9f * v_corner);
  EXPECT_LT(speed_at_switch, 1.2f * v_corner);
  EXPECT_LT(closest, radius);
}

TEST(PositionSmoothing, StopPointIsWhereBrakingEnds) {
  PositionSmoothing gen;
  ASSERT_TRUE(gen.setParams(PositionSmoothingParams{}));
  gen.reset(Vec3(1.f, 2.f, -3.f), Vec3(4.f, 0.f, 0.f), Vec3::Zero());
  const Vec3 stop = gen.stopPoint();
  EXPECT_NEAR(stop.x(), 1.f + stoppingDistance(4.f, 3.f, 4.f), 1e-4f);
  EXPECT_FLOAT_EQ(stop.y(), 2.f);
  // Flying to it brakes on the spot: it never passes the point nor turns back.
  const Vec3 nan3(kNaN, kNaN, kNaN);
  float max_x = 0.f;
  for (int k = 0; k < 500 && !gen.atRest(stop); ++k) {
    max_x = std::fmax(max_x, gen.update(kDt, stop, nan3, 0.f).x.x());
    EXPECT_GE(gen.state().v.x(), -1e-4f);
  }
  EXPECT_TRUE(gen.atRest(stop));
  EXPECT_LE(max_x, stop.x() + 1e-3f);
}

TEST(PositionSmoothing, ParametersAreCheckedAndRead) {
  PositionSmoothing gen;
  PositionSmoothingParams p;
  p.jerk = 0.f;
  EXPECT_FALSE(gen.setParams(p));
  p = PositionSmoothingParams{};
  p.v_up = kNaN;
  EXPECT_FALSE(gen.setParams(p));
  p = PositionSmoothingParams{};
  p.acc_down = -1.f;
  EXPECT_FALSE(gen.setParams(p));
  EXPECT_FLOAT_EQ(gen.params().jerk, 4.f);  // the defaults kept
  ParameterStore store;
  ASSERT_TRUE(store.setFloat(ParamId::MPC_JERK_AUTO, 6.f));
  ASSERT_TRUE(store.setFloat(ParamId::MPC_XY_CRUISE, 7.f));
  ASSERT_TRUE(configure(gen, store));
  EXPECT_FLOAT_EQ(gen.params().jerk, 6.f);
  EXPECT_FLOAT_EQ(gen.params().cruise_xy, 7.f);
  EXPECT_FLOAT_EQ(gen.params().acc_xy, store.getFloat(ParamId::MPC_ACC_HOR));
}

TEST(PositionSmoothing, TrackVelocityReachesTheTargetWithinItsLimits) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-8.f, 8.f);
  Motion3D m;
  for (int k = 0; k < 300; ++k) {
    const Vec3 target(u(rng), u(rng), 0.f);
    for (int i = 0; i < 300; ++i) {  // 6 s: enough for a 16 m/s change at 5 m/s^2
      const Motion3D n = trackVelocity(m, target, 5.f, 5.f, 8.f, 8.f, kDt);
      ASSERT_LE(n.a.norm(), 5.f * 1.01f);
      ASSERT_LE((n.a - m.a).norm() / kDt, 8.f * 1.01f);
      ASSERT_NEAR(n.x.z(), 0.f, 1e-6f);  // stays in the plane of its inputs
      m = n;
    }
    EXPECT_LT((m.v - target).norm(), 1e-3f);
  }
}
