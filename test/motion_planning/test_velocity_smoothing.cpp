// The 1-D jerk-limited profiles: hand-computed cases, the closed forms against each other, and
// approach() on thousands of random goals (limits kept within 1 %, no overshoot past the goal, at
// rest at the goal, as fast as the closed-form time of the straight segment).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fullact/motion_planning/VelocitySmoothing.hpp"

using namespace fullact;

namespace {

// Rest-to-rest time of a jerk-limited straight segment, in double, written out separately from the
// library's: accelerate to the peak speed, cruise, and slow down symmetrically.
double closedFormTime(double d, double v, double a, double j) {
  auto ramp = [a, j](double speed) {
    return speed >= a * a / j ? speed / a + a / j : 2.0 * std::sqrt(speed / j);
  };
  const double d_ramp = v * ramp(v);  // accelerating to v and back
  if (d_ramp <= d) return 2.0 * ramp(v) + (d - d_ramp) / v;
  // Peak speed below v: bisection on d = v_p ramp(v_p).
  double lo = 0.0, hi = v;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (mid * ramp(mid) < d ? lo : hi) = mid;
  }
  return 2.0 * ramp(0.5 * (lo + hi));
}

}  // namespace

TEST(VelocitySmoothing, HandComputedProfiles) {
  // Rest to 3 m/s with A = J = 4: the peak sqrt(J dv) = 3.464 stays below A, no hold; 0.866 s up,
  // 0.866 s down; the average speed is 1.5 m/s by symmetry.
  JerkProfile p = planVelocityChange(0.f, 0.f, 3.f, 4.f, 4.f);
  EXPECT_NEAR(p.duration[0], std::sqrt(3.f / 4.f), 1e-5f);
  EXPECT_NEAR(p.duration[1], 0.f, 1e-6f);
  EXPECT_NEAR(p.duration[2], std::sqrt(3.f / 4.f), 1e-5f);
  Motion1D end = advance(Motion1D{}, p, p.total());
  EXPECT_NEAR(end.v, 3.f, 1e-5f);
  EXPECT_NEAR(end.a, 0.f, 1e-6f);
  EXPECT_NEAR(end.x, 1.5f * 2.f * std::sqrt(0.75f), 1e-4f);
  // Rest to 10 m/s with A = 4, J = 8: 0.5 s ramps and a 2 s hold at 4 m/s^2; 3 s, 15 m.
  p = planVelocityChange(0.f, 0.f, 10.f, 4.f, 8.f);
  EXPECT_NEAR(p.duration[0], 0.5f, 1e-6f);
  EXPECT_NEAR(p.duration[1], 2.f, 1e-5f);
  EXPECT_NEAR(p.duration[2], 0.5f, 1e-6f);
  EXPECT_NEAR(profileEnd(Motion1D{}, p), 15.f, 1e-4f);
  // Down from 10 m/s with the same limits: the mirror image.
  p = planVelocityChange(0.f, 10.f, 0.f, 4.f, 8.f);
  EXPECT_FLOAT_EQ(p.jerk[0], -8.f);
  EXPECT_NEAR(profileEnd(Motion1D{0.f, 10.f, 0.f}, p), 15.f, 1e-4f);
  EXPECT_NEAR(stoppingDistance(10.f, 4.f, 8.f), 15.f, 1e-4f);
  // Already accelerating (2 m/s^2) toward a target it reaches by letting go of the acceleration:
  // v + a^2 / 2J = 1 + 4 / 16 = 1.25: only the ramp down, 0.25 s.
  p = planVelocityChange(2.f, 1.f, 1.25f, 4.f, 8.f);
  EXPECT_NEAR(p.total(), 0.25f, 1e-5f);
  EXPECT_NEAR(advance(Motion1D{0.f, 1.f, 2.f}, p, 1.f).v, 1.25f, 1e-5f);
  // Beyond the acceleration limit (6 > 4): first back to 4.
  p = planVelocityChange(6.f, 0.f, 20.f, 4.f, 8.f);
  EXPECT_FLOAT_EQ(p.jerk[0], -8.f);
  EXPECT_NEAR(p.duration[0], 0.25f, 1e-6f);
  EXPECT_NEAR(advance(Motion1D{0.f, 0.f, 6.f}, p, p.total()).v, 20.f, 1e-4f);
  // Rest-to-rest closed form: V = 10, A = 4, J = 8 over 40 m: 3 s up, 1 s at 10 m/s, 3 s down.
  EXPECT_NEAR(restToRestTime(40.f, 10.f, 4.f, 8.f), 7.f, 1e-5f);
  // Short: 2 m with A = J = 4: peak speed v with 2 v sqrt(v / J) = 2 -> v = 4^(1/3) = 1.587 m/s,
  // its acceleration sqrt(J v) = 2.52 below A; time 4 sqrt(v / J) = 2.520 s.
  EXPECT_NEAR(restToRestTime(2.f, 5.f, 4.f, 4.f), 4.f * std::sqrt(std::cbrt(4.f) / 4.f), 1e-4f);
}

TEST(VelocitySmoothing, ClosedFormsAgreeOnRandomInputs) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> speed(0.f, 20.f), acc(0.5f, 15.f), jerk(0.5f, 80.f),
      dist(0.f, 200.f);
  for (int k = 0; k < 5000; ++k) {
    const float a = acc(rng), j = jerk(rng), d = dist(rng), v_exit = 0.3f * speed(rng);
    // maxSpeedForDistance inverts the braking profile: from that speed the slow-down to v_exit
    // takes exactly d.
    const float v = maxSpeedForDistance(d, v_exit, a, j);
    ASSERT_GE(v, v_exit);
    const float covered =
        profileEnd(Motion1D{0.f, v, 0.f}, planVelocityChange(0.f, v, v_exit, a, j));
    EXPECT_NEAR(covered, d, 1e-3f * (1.f + d)) << "a " << a << " j " << j << " v_exit " << v_exit;
    // The library's rest-to-rest time against the double bisection.
    const float v_max = 0.5f + speed(rng);
    EXPECT_NEAR(restToRestTime(d, v_max, a, j), closedFormTime(d, v_max, a, j),
                1e-3 * (1.0 + closedFormTime(d, v_max, a, j)));
  }
}

// approach() on random goals from rest, dt 20 ms (the position loop): the limits never exceeded
// (1 %), no overshoot past the goal, at rest there, within the closed-form time plus what the step
// costs.
TEST(VelocitySmoothing, ApproachKeepsLimitsStopsAtTheGoalInTheClosedFormTime) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> speed(0.5f, 20.f), acc(0.5f, 15.f), jerk(0.5f, 80.f),
      unit(0.f, 1.f);
  const float dt = 0.02f;
  double worst_time_ratio = 0.0, worst_overshoot = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const float v_max = speed(rng), a_max = acc(rng), j_max = jerk(rng);
    const float goal = 0.02f + 100.f * unit(rng) * unit(rng);
    Motion1D m;
    int steps = 0;
    const double t_plan = closedFormTime(goal, v_max, a_max, j_max);
    const int limit = static_cast<int>(3.0 * t_plan / dt) + 200;
    bool at_rest = false;
    for (; steps < limit && !at_rest; ++steps) {
      const Motion1D n = approach(m, goal - m.x, v_max, 0.f, a_max, j_max, dt);
      ASSERT_LE(std::fabs(n.v), v_max * 1.01f);
      ASSERT_LE(std::fabs(n.a), a_max * 1.01f);
      ASSERT_LE(std::fabs(n.a - m.a) / dt, j_max * 1.01f);
      ASSERT_LE(n.x, goal + 0.05f) << "overshoot, goal " << goal;
      worst_overshoot = std::fmax(worst_overshoot, n.x - goal);
      m = n;
      at_rest = std::fabs(goal - m.x) < 1e-3f && std::fabs(m.v) < 1e-4f;
    }
    ASSERT_TRUE(at_rest) << "goal " << goal << " v " << v_max << " a " << a_max << " j " << j_max;
    const double t = steps * static_cast<double>(dt);
    worst_time_ratio = std::fmax(worst_time_ratio, (t - 2.0 * dt) / t_plan);
    EXPECT_LE(t, 1.02 * t_plan + 2.0 * dt) << "goal " << goal;
    EXPECT_GE(t, t_plan - dt);
  }
  std::printf("approach: worst (t - 2 dt) / t_plan %.4f, worst overshoot %.2e m\n",
              worst_time_ratio, worst_overshoot);
}

TEST(VelocitySmoothing, TrackerFollowsTargetsWithinItsLimits) {
  VelocitySmoothing vs;
  EXPECT_FALSE(vs.setLimits(0.f, 1.f));
  EXPECT_FALSE(vs.setLimits(1.f, kNaN));
  ASSERT_TRUE(vs.setLimits(5.f, 8.f));
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> target(-10.f, 10.f);
  float v_target = 0.f;
  Motion1D last = vs.state();
  for (int k = 0; k < 20000; ++k) {
    if (k % 250 == 0) v_target = target(rng);  // a new stick position every 5 s
    const Motion1D& s = vs.update(0.02f, v_target);
    ASSERT_LE(std::fabs(s.a), 5.f * 1.0001f);
    ASSERT_LE(std::fabs(s.a - last.a) / 0.02f, 8.f * 1.0001f);
    last = s;
    if (k % 250 == 249) {
      EXPECT_NEAR(s.v, v_target, 1e-4f);  // 4.6 s for a 20 m/s step
    }
  }
}
