// Wind, turbulence, gusts, injected wrenches, sensor noise and determinism of the SITL model.
#include <gtest/gtest.h>

#include <cstring>
#include <deque>

#include "sim_test_util.hpp"

using namespace simtest;

TEST(SimWind, OneMinusCosineGustShape) {
  const Gust g{2.0, 4.0, Vec3d(6.0, -2.0, 1.0)};
  EXPECT_TRUE(Wind::gustVelocity(g, 1.999).isZero());
  EXPECT_TRUE(Wind::gustVelocity(g, 2.0).isZero());
  EXPECT_LT((Wind::gustVelocity(g, 3.0) - 0.5 * g.peak).norm(), 1e-12);
  EXPECT_LT((Wind::gustVelocity(g, 4.0) - g.peak).norm(), 1e-12);
  EXPECT_LT((Wind::gustVelocity(g, 5.0) - 0.5 * g.peak).norm(), 1e-12);
  EXPECT_LT(Wind::gustVelocity(g, 6.0).norm(), 1e-12);
  EXPECT_TRUE(Wind::gustVelocity(g, 6.001).isZero());
  // Symmetric about the middle and never above the peak.
  for (double s = 0.0; s <= 2.0; s += 0.01) {
    const Vec3d a = Wind::gustVelocity(g, 4.0 - s);
    const Vec3d b = Wind::gustVelocity(g, 4.0 + s);
    ASSERT_LT((a - b).norm(), 1e-12);
    ASSERT_LE(a.norm(), g.peak.norm() + 1e-12);
  }
}

TEST(SimWind, GustPushesTheVehicleThroughDrag) {
  VehicleDesc v = paperHexarotor();
  EnvironmentDesc env = emptySky();
  env.wind.steady = Vec3d(0.0, 2.0, 0.0);
  env.wind.gusts.push_back({1.0, 2.0, Vec3d(4.0, 0.0, 0.0)});
  Simulator sim;
  std::string why;
  ASSERT_TRUE(sim.init(v, env, 1e-3, why)) << why;
  startAt(sim, Vec3d(0.0, 0.0, -10.0), hoverCommand(v));
  for (int k = 0; k < 2000; ++k) {
    sim.step(uniform(hoverCommand(v), 6));
  }
  EXPECT_NEAR(sim.time(), 2.0, 1e-12);
  // At the start of the last step (t = 1.999) the gust is at its peak.
  const Vec3d wind = sim.forces().wind;
  EXPECT_LT((wind - Vec3d(4.0, 2.0, 0.0)).norm(), 1e-3);
  EXPECT_LT((sim.forces().drag_force - v.drag_linear * (wind - sim.state().velocity)).norm(), 0.05);
  EXPECT_GT(sim.state().velocity.x(), 0.01);
  EXPECT_GT(sim.state().velocity.y(), 0.01);
}

TEST(SimWind, LowAltitudeDrydenParameters) {
  // Hand computed at h = 20 ft (6.096 m), w20 = 15 m/s: sigma_w = 1.5, 0.177 + 0.000823 * 20 =
  // 0.19346, sigma_u = 1.5 / 0.19346^0.4 = 2.89371, L_u = 20 / 0.19346^1.2 ft = 43.7659 m, L_w
  // = 6.096 m.
  const DrydenTurbulence d = DrydenTurbulence::lowAltitude(6.096, 15.0);
  EXPECT_NEAR(d.sigma.z(), 1.5, 1e-12);
  EXPECT_NEAR(d.sigma.x(), 2.89371, 1e-5);
  EXPECT_NEAR(d.sigma.y(), 2.89371, 1e-5);
  EXPECT_NEAR(d.length.x(), 43.7659, 1e-3);
  EXPECT_NEAR(d.length.z(), 6.096, 1e-9);
  // Clamped to the model's stated range.
  EXPECT_EQ(DrydenTurbulence::lowAltitude(0.0, 10.0).length.z(), 3.0);
  EXPECT_EQ(DrydenTurbulence::lowAltitude(1e4, 10.0).length.z(), 300.0);
}

TEST(SimWind, DrydenVarianceAndCorrelationOverALongRun) {
  WindDesc desc;
  desc.steady = Vec3d(0.0, 5.0, 0.0);  // wind toward east: u axis = east, v axis = south
  desc.turbulence.sigma = Vec3d(1.5, 1.0, 0.5);
  desc.turbulence.length = Vec3d(50.0, 50.0, 20.0);
  desc.turbulence.airspeed = 5.0;  // T_u = T_v = 10 s, T_w = 4 s
  const double dt = 0.01;
  Wind wind(desc, dt, 7);
  const int lag_u = 1000;  // 10 s = T_u, T_v
  const int lag_w = 400;   // 4 s = T_w
  const long n = 2000000;  // 20000 s = 2000 T_u
  std::deque<Vec3d> history;
  Vec3d sum = Vec3d::Zero();
  Vec3d sq = Vec3d::Zero();
  Vec3d lagged = Vec3d::Zero();
  long lagged_n = 0;
  for (long k = 0; k < n; ++k) {
    wind.step();
    // Wind axes: u = east (NED y), v = south (-x), w = down (z).
    const Vec3d t = wind.turbulence();
    const Vec3d uvw(t.y(), -t.x(), t.z());
    sum += uvw;
    sq += uvw.cwiseProduct(uvw);
    history.push_back(uvw);
    if (history.size() > static_cast<size_t>(lag_u)) {
      const Vec3d& old_u = history.front();
      const Vec3d& old_w = history[history.size() - 1 - static_cast<size_t>(lag_w)];
      lagged += Vec3d(uvw.x() * old_u.x(), uvw.y() * old_u.y(), uvw.z() * old_w.z());
      ++lagged_n;
      history.pop_front();
    }
  }
  const Vec3d mean = sum / static_cast<double>(n);
  const Vec3d var = sq / static_cast<double>(n) - mean.cwiseProduct(mean);
  const Vec3d sigma2 = desc.turbulence.sigma.cwiseProduct(desc.turbulence.sigma);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(var(i) / sigma2(i), 1.0, 0.2) << "axis " << i;
    EXPECT_LT(std::fabs(mean(i)), 0.2 * desc.turbulence.sigma(i)) << "axis " << i;
  }
  // Normalised autocorrelation at lag T: exp(-1) for u, (1 - 1/2) exp(-1) for v and w.
  const Vec3d rho = (lagged / static_cast<double>(lagged_n)).cwiseQuotient(sigma2);
  EXPECT_NEAR(rho.x(), std::exp(-1.0), 0.07);
  EXPECT_NEAR(rho.y(), 0.5 * std::exp(-1.0), 0.07);
  EXPECT_NEAR(rho.z(), 0.5 * std::exp(-1.0), 0.07);
}

TEST(SimWind, TurbulenceStartsInItsStationaryDistribution) {
  WindDesc desc;
  desc.turbulence.sigma = Vec3d(2.0, 1.0, 0.5);
  desc.turbulence.airspeed = 3.0;
  Vec3d sq = Vec3d::Zero();
  const int seeds = 4000;
  for (int s = 0; s < seeds; ++s) {
    const Wind wind(desc, 1e-3, static_cast<uint64_t>(s));
    sq += wind.turbulence().cwiseProduct(wind.turbulence());
  }
  const Vec3d var = sq / seeds;  // no mean wind: u = north, v = east, w = down
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(var(i) / (desc.turbulence.sigma(i) * desc.turbulence.sigma(i)), 1.0, 0.1) << i;
  }
}

TEST(SimWind, NoTurbulenceMeansSteadyWindOnly) {
  WindDesc desc;
  desc.steady = Vec3d(1.0, 2.0, 0.5);
  Wind wind(desc, 1e-3, 3);
  for (int k = 0; k < 100; ++k) {
    wind.step();
  }
  EXPECT_EQ(wind.velocity(0.1), desc.steady);
  EXPECT_TRUE(wind.turbulence().isZero());
}

TEST(SimRandom, GaussianStreamHasUnitMomentsAndIsReproducible) {
  GaussianRng a(11);
  GaussianRng b(11);
  double sum = 0.0;
  double sq = 0.0;
  double quad = 0.0;
  const int n = 400000;
  for (int k = 0; k < n; ++k) {
    const double x = a.next();
    ASSERT_EQ(x, b.next());
    sum += x;
    sq += x * x;
    quad += x * x * x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sq / n, 1.0, 0.01);
  EXPECT_NEAR(quad / n, 3.0, 0.05);  // Gaussian kurtosis
  for (int k = 0; k < 10000; ++k) {
    const double u = a.uniformOpen();
    ASSERT_GT(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
  EXPECT_NE(deriveSeed(1, 0), deriveSeed(1, 1));
  EXPECT_NE(deriveSeed(1, 0), deriveSeed(2, 0));
}

TEST(SimInjection, WrenchWindowAppliesOnlyInsideItsInterval) {
  VehicleDesc v = paperHexarotor();
  v.drag_linear = 0.0;
  EnvironmentDesc env = emptySky();
  env.wrenches.push_back({0.2, 0.4, Vec3d(7.427, 0.0, 0.0), Vec3d(0.0, 0.0, 0.0)});
  Simulator sim;
  std::string why;
  ASSERT_TRUE(sim.init(v, env, 1e-3, why)) << why;
  startAt(sim, Vec3d(0.0, 0.0, -10.0), hoverCommand(v));
  for (int k = 0; k < 1000; ++k) {
    const double t = sim.time();
    sim.step(uniform(hoverCommand(v), 6));
    const bool inside = t >= 0.2 && t < 0.4;
    ASSERT_NEAR(sim.forces().external_force.x(), inside ? 7.427 : 0.0, 1e-12) << t;
  }
  // 1 m/s^2 for 0.2 s.
  EXPECT_NEAR(sim.state().velocity.x(), 0.2, 1e-9);
}

TEST(SimNoise, MeasuredStateHasTheConfiguredDeviation) {
  EnvironmentDesc env = emptySky();
  env.noise.position = 0.1;
  env.noise.velocity = 0.05;
  env.noise.attitude = 0.01;
  env.noise.rate = 0.02;
  Simulator sim;
  std::string why;
  ASSERT_TRUE(sim.init(paperHexarotor(), env, 1e-3, why)) << why;
  startAt(sim, Vec3d(1.0, 2.0, -3.0), 0.0);
  const State truth = sim.state();
  Eigen::Vector4d sq = Eigen::Vector4d::Zero();
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const State m = sim.measuredState();
    sq(0) += (m.position - truth.position).squaredNorm();
    sq(1) += (m.velocity - truth.velocity).squaredNorm();
    const double angle = m.attitude.angularDistance(truth.attitude);
    sq(2) += angle * angle;
    sq(3) += (m.rates - truth.rates).squaredNorm();
    ASSERT_NEAR(m.attitude.norm(), 1.0, 1e-12);
  }
  const Eigen::Vector4d rms = (sq / (3.0 * n)).cwiseSqrt();
  EXPECT_NEAR(rms(0) / 0.1, 1.0, 0.03);
  EXPECT_NEAR(rms(1) / 0.05, 1.0, 0.03);
  EXPECT_NEAR(rms(2) / 0.01, 1.0, 0.03);
  EXPECT_NEAR(rms(3) / 0.02, 1.0, 0.03);
  // Reading the noise does not disturb the true state.
  EXPECT_EQ(sim.state().position, truth.position);

  Simulator clean;
  std::string why_clean;
  ASSERT_TRUE(clean.init(paperHexarotor(), emptySky(), 1e-3, why_clean)) << why_clean;
  const State exact = clean.measuredState();
  EXPECT_EQ(exact.position, clean.state().position);
  EXPECT_EQ(exact.attitude.coeffs(), clean.state().attitude.coeffs());
}

namespace {

// A busy scenario: turbulence, gusts, wall contact, failure, noise, and commands that vary.
EnvironmentDesc busy(uint64_t seed) {
  EnvironmentDesc env;
  env.seed = seed;
  env.wind.steady = Vec3d(3.0, 1.0, 0.0);
  env.wind.turbulence = DrydenTurbulence::lowAltitude(5.0, 8.0);
  env.wind.gusts.push_back({0.5, 1.0, Vec3d(0.0, 5.0, 0.0)});
  Wall w;
  w.point = Vec3d(0.8, 0.0, 0.0);
  env.walls.push_back(w);
  env.failures.push_back({5, 2.5, 0.3});
  env.noise.position = 0.02;
  env.noise.attitude = 0.005;
  return env;
}

struct Trace {
  std::vector<double> values;
  void add(const Vec3d& v) { values.insert(values.end(), v.data(), v.data() + 3); }
  void add(const Quatd& q) {
    values.insert(values.end(), q.coeffs().data(), q.coeffs().data() + 4);
  }
};

Trace run(uint64_t seed) {
  const VehicleDesc v = paperHexarotor();
  Simulator sim;
  std::string why;
  Trace tr;
  if (!sim.init(v, busy(seed), 1e-3, why)) {
    ADD_FAILURE() << why;
    return tr;
  }
  const double u_h = hoverCommand(v);
  for (int k = 0; k < 3000; ++k) {
    Commands u{};
    for (int i = 0; i < 6; ++i) {
      u[static_cast<size_t>(i)] = u_h * 1.1 + 0.05 * std::sin(0.01 * k + i);
    }
    sim.step(u);
    const State m = sim.measuredState();
    tr.add(sim.state().position);
    tr.add(sim.state().velocity);
    tr.add(sim.state().attitude);
    tr.add(sim.state().rates);
    tr.add(m.position);
    tr.add(m.attitude);
    tr.add(sim.forces().wind);
    tr.add(sim.forces().contact_force);
  }
  return tr;
}

}  // namespace

TEST(SimDeterminism, SameSeedIsBitIdenticalOtherSeedDiffers) {
  const Trace a = run(1234);
  const Trace b = run(1234);
  const Trace c = run(1235);
  ASSERT_EQ(a.values.size(), b.values.size());
  EXPECT_EQ(std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(double)), 0);
  ASSERT_EQ(a.values.size(), c.values.size());
  EXPECT_NE(std::memcmp(a.values.data(), c.values.data(), a.values.size() * sizeof(double)), 0);
  for (double x : a.values) {
    ASSERT_TRUE(std::isfinite(x));
  }
}
