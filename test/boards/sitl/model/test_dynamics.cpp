// Rigid-body, rotor and ESC checks of the SITL model against analytic results.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "sim_test_util.hpp"

using namespace simtest;

namespace {

// A body whose inertia has distinct principal moments and principal axes off the body axes.
Mat3d skewInertia() {
  Mat3d j;
  j << 0.20, 0.01, -0.02, 0.01, 0.30, 0.015, -0.02, 0.015, 0.40;
  return j;
}

}  // namespace

TEST(SimDynamics, FreeFallMatchesHalfGTSquared) {
  VehicleDesc v = paperHexarotor();
  v.drag_linear = 0.0;
  Simulator sim;
  std::string why;
  ASSERT_TRUE(sim.init(v, emptySky(), 1e-3, why)) << why;
  startAt(sim, Vec3d(1.0, -2.0, -200.0), 0.0);
  const Commands off{};
  for (int k = 0; k < 5000; ++k) {
    sim.step(off);
  }
  const double t = sim.time();
  EXPECT_DOUBLE_EQ(t, 5.0);
  const double drop = sim.state().position.z() + 200.0;
  EXPECT_NEAR(drop / (0.5 * kGravity * t * t), 1.0, 1e-6);
  EXPECT_NEAR(sim.state().velocity.z() / (kGravity * t), 1.0, 1e-6);
  EXPECT_DOUBLE_EQ(sim.state().position.x(), 1.0);
  EXPECT_DOUBLE_EQ(sim.state().position.y(), -2.0);
  EXPECT_NEAR(sim.forces().specific_force.norm(), 0.0, 1e-12);  // weightless
}

TEST(SimDynamics, FallWithLinearDragApproachesTerminalVelocity) {
  VehicleDesc v = paperHexarotor();
  v.drag_linear = 2.0;
  Simulator sim;
  std::string why;
  ASSERT_TRUE(sim.init(v, emptySky(), 1e-3, why)) << why;
  startAt(sim, Vec3d(0.0, 0.0, -500.0), 0.0);
  for (int k = 0; k < 4000; ++k) {
    sim.step(Commands{});
  }
  // m v' = m g - k v  ->  v = (m g / k)(1 - exp(-k t / m))
  const double vt = v.mass * kGravity / v.drag_linear;
  const double expected = vt * (1.0 - std::exp(-v.drag_linear * sim.time() / v.mass));
  EXPECT_NEAR(sim.state().velocity.z() / expected, 1.0, 1e-9);
}

TEST(SimDynamics, PaperHexarotorHoversAtAnalyticCommand) {
  const VehicleDesc v = paperHexarotor();
  const double u_h = hoverCommand(v);
  EXPECT_NEAR(u_h, 0.53165, 1e-4);  // m g / 137.0 N
  Simulator sim;
  std::string why;
  ASSERT_TRUE(sim.init(v, emptySky(), 1e-3, why)) << why;
  startAt(sim, Vec3d(0.0, 0.0, -10.0), u_h);
  for (int k = 0; k < 10000; ++k) {
    sim.step(uniform(u_h, 6));
  }
  EXPECT_LT((sim.state().position - Vec3d(0.0, 0.0, -10.0)).norm(), 1e-6);
  EXPECT_LT(sim.state().velocity.norm(), 1e-6);
  EXPECT_LT(sim.state().rates.norm(), 1e-9);
  EXPECT_LT(sim.state().attitude.angularDistance(Quatd::Identity()), 1e-9);
  const double per_rotor = v.mass * kGravity / (6.0 * std::cos(30.0 * kPi / 180.0));
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(sim.rotorThrust(i), 14.0, 0.05);
    EXPECT_NEAR(sim.rotorThrust(i) / per_rotor, 1.0, 1e-9);
  }
}

TEST(SimDynamics, PaperHexarotorRotorLimitsMatchDesign) {
  const VehicleDesc v = paperHexarotor();
  double fz = 0.0;
  for (const RotorDesc& r : v.rotors) {
    EXPECT_NEAR(r.maxThrust(), 26.365, 1e-3);
    EXPECT_NEAR(r.kf * r.w_min * r.w_min, 0.593, 1e-3);
    EXPECT_NEAR(r.axis.norm(), 1.0, 1e-12);
    fz += -r.maxThrust() * r.axis.z();
  }
  EXPECT_NEAR(fz, 137.0, 0.05);
}

TEST(SimDynamics, PureTorqueGivesInverseInertiaTimesTorque) {
  VehicleDesc v = paperHexarotor();
  v.inertia = skewInertia();
  v.drag_angular = 0.0;
  Simulator sim;
  std::string why;
  ASSERT_TRUE(sim.init(v, emptySky(), 1e-3, why)) << why;
  startAt(sim, Vec3d(0.0, 0.0, -50.0), 0.0);
  const Vec3d tau(0.3, -0.2, 0.1);
  sim.setExternalWrench(Vec3d::Zero(), tau);
  const Vec3d alpha = v.inertia.inverse() * tau;
  EXPECT_LT((sim.evaluate().angular_acceleration - alpha).norm(), 1e-12);
  sim.step(Commands{});
  EXPECT_LT((sim.forces().angular_acceleration - alpha).norm(), 1e-12);
  // From rest the gyroscopic term is second order in t: after one step w = alpha dt to O(dt^2).
  EXPECT_LT((sim.state().rates / sim.dt() - alpha).norm() / alpha.norm(), 1e-6);
  EXPECT_LT(sim.forces().acceleration.head<2>().norm(), 1e-12);  // no force from a pure torque
}

// An injected wrench in NED or in body axes, on a vehicle yawed 90 deg (body x = East) and rolled:
// a body force turns with the vehicle, a NED torque is turned into the body's axes.
TEST(SimDynamics, InjectedWrenchAxes) {
  VehicleDesc v = paperHexarotor();
  v.drag_angular = 0.0;
  v.drag_linear = 0.0;
  const Quatd q =
      Quatd(Eigen::AngleAxisd(M_PI / 2, Vec3d::UnitZ()) * Eigen::AngleAxisd(0.3, Vec3d::UnitX()));
  const Mat3d r = q.toRotationMatrix();
  struct Case {
    Axes force_axes;
    Axes torque_axes;
    Vec3d accel;  // m/s^2, NED, gravity included
    Vec3d alpha;  // rad/s^2, body
  };
  const Vec3d f(2.0, 0.0, 0.0);
  const Vec3d tau(0.0, 0.0, 0.5);
  const Vec3d g(0.0, 0.0, kGravity);
  const Case cases[] = {
      {Axes::Ned, Axes::Body, f / v.mass + g, v.inertia.inverse() * tau},
      {Axes::Body, Axes::Body, r * f / v.mass + g, v.inertia.inverse() * tau},
      {Axes::Ned, Axes::Ned, f / v.mass + g, v.inertia.inverse() * (r.transpose() * tau)},
      {Axes::Body, Axes::Ned, r * f / v.mass + g, v.inertia.inverse() * (r.transpose() * tau)},
  };
  // Body x along East: a body force of (2, 0, 0) pushes East, not North.
  EXPECT_LT((r * f - Vec3d(0.0, 2.0, 0.0)).norm(), 1e-12);
  for (const Case& c : cases) {
    EnvironmentDesc env = emptySky();
    env.wrenches.push_back({0.0, 1.0, f, tau, c.force_axes, c.torque_axes});
    Simulator sim;
    std::string why;
    ASSERT_TRUE(sim.init(v, env, 1e-3, why)) << why;
    State s;
    s.position = Vec3d(0.0, 0.0, -50.0);
    s.attitude = q;
    sim.setState(s);
    const Forces fo = sim.evaluate();
    EXPECT_LT((fo.acceleration - c.accel).norm(), 1e-12);
    EXPECT_LT((fo.angular_acceleration - c.alpha).norm(), 1e-12);
    EXPECT_LT((fo.external_force - (c.accel - g) * v.mass).norm(), 1e-12);  // reported in NED
  }
}

TEST(SimDynamics, TorqueFreeRotationConservesEnergyAndMomentum) {
  VehicleDesc v = paperHexarotor();
  v.inertia = skewInertia();
  v.drag_angular = 0.0;
  v.drag_linear = 0.0;
  Simulator sim;
  std::string why;
  ASSERT_TRUE(sim.init(v, emptySky(), 1e-3, why)) << why;
  State s;
  s.position = Vec3d(0.0, 0.0, -1000.0);
  s.rates = Vec3d(1.0, -0.5, 2.0);
  s.attitude = Quatd(Eigen::AngleAxisd(0.7, Vec3d(1.0, 2.0, 3.0).normalized()));
  sim.setState(s);
  auto energy = [&] { return 0.5 * sim.state().rates.dot(v.inertia * sim.state().rates); };
  auto momentum = [&] { return Vec3d(sim.state().attitude * (v.inertia * sim.state().rates)); };
  const double e0 = energy();
  const Vec3d l0 = momentum();
  double worst_e = 0.0;
  double worst_l = 0.0;
  for (int k = 0; k < 10000; ++k) {
    sim.step(Commands{});
    worst_e = std::max(worst_e, std::fabs(energy() - e0) / e0);
    worst_l = std::max(worst_l, (momentum() - l0).norm() / l0.norm());
  }
  EXPECT_LT(worst_e, 1e-6);
  EXPECT_LT(worst_l, 1e-6);
  // It did rotate: the body rates changed (not a principal axis spin).
  EXPECT_GT((sim.state().rates - s.rates).norm(), 0.1);
  EXPECT_NEAR(sim.state().attitude.norm(), 1.0, 1e-14);
}

TEST(SimDynamics, MotorFirstOrderResponseUpAndDown) {
  VehicleDesc v = paperHexarotor();
  for (RotorDesc& r : v.rotors) {
    r.tau_up = 0.01;
    r.tau_down = 0.03;
  }
  Simulator sim;
  std::string why;
  ASSERT_TRUE(sim.init(v, emptySky(), 1e-3, why)) << why;
  startAt(sim, Vec3d(0.0, 0.0, -100.0), 0.0);
  const double w_max = v.rotors[0].w_max;
  for (int k = 0; k < 10; ++k) {  // one tau_up
    sim.step(uniform(1.0, 6));
  }
  EXPECT_NEAR(sim.rotorSpeed(0) / w_max, 1.0 - std::exp(-1.0), 1e-12);
  for (int k = 0; k < 200; ++k) {
    sim.step(uniform(1.0, 6));
  }
  const double w0 = sim.rotorSpeed(0);
  EXPECT_NEAR(w0 / w_max, 1.0, 1e-8);
  const double target = w_max * std::sqrt(0.25);
  for (int k = 0; k < 30; ++k) {  // one tau_down
    sim.step(uniform(0.25, 6));
  }
  EXPECT_NEAR((w0 - sim.rotorSpeed(0)) / (w0 - target), 1.0 - std::exp(-1.0), 1e-12);
}

TEST(SimDynamics, EscLinearisesThrustAndHandlesBadCommands) {
  VehicleDesc v = paperHexarotor();
  v.rotors[1].bidirectional = true;
  v.rotors[1].w_min = 0.0;
  Simulator sim;
  std::string why;
  ASSERT_TRUE(sim.init(v, emptySky(), 1e-3, why)) << why;
  startAt(sim, Vec3d(0.0, 0.0, -1000.0), 0.0);
  const double ct = v.rotors[0].maxThrust();
  const double u_min = v.rotors[0].minCommand();
  EXPECT_NEAR(u_min, 0.0225, 1e-12);
  struct Case {
    double u;
    double thrust0;  // expected steady thrust of rotor 0 (unidirectional)
    double thrust1;  // and of rotor 1 (bidirectional)
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Case cases[] = {
      {0.5, 0.5 * ct, 0.5 * ct},
      {0.9, 0.9 * ct, 0.9 * ct},
      {0.01, u_min * ct, 0.01 * ct},  // idle floor only for the unidirectional one
      {0.0, 0.0, 0.0},
      {-0.5, 0.0, -0.5 * ct},
      {3.0, ct, ct},
      {-3.0, 0.0, -ct},
      {nan, 0.0, 0.0},
      {std::numeric_limits<double>::infinity(), 0.0, 0.0}};
  for (const Case& c : cases) {
    for (int k = 0; k < 400; ++k) {  // 40 time constants
      sim.step(uniform(c.u, 6));
    }
    EXPECT_NEAR(sim.rotorThrust(0), c.thrust0, 1e-9 * ct) << "u = " << c.u;
    EXPECT_NEAR(sim.rotorThrust(1), c.thrust1, 1e-9 * ct) << "u = " << c.u;
  }
}

TEST(SimDynamics, RotorWrenchMatchesControllerEffectivenessColumns) {
  // Property: at steady speeds the plant's wrench is sum u_i (ct a_i, ct (p_i x a_i) - ct km_i
  // a_i), the controller's effectiveness (PX4 ActuatorEffectivenessRotors semantics), including the
  // yaw sign.
  const VehicleDesc v = paperHexarotor();
  Simulator sim;
  std::string why;
  ASSERT_TRUE(sim.init(v, emptySky(), 1e-3, why)) << why;
  std::mt19937_64 gen(42);
  std::uniform_real_distribution<double> dist(v.rotors[0].minCommand(), 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    std::array<double, kMaxRotors> w{};
    Vec3d f = Vec3d::Zero();
    Vec3d m = Vec3d::Zero();
    for (size_t i = 0; i < v.rotors.size(); ++i) {
      const RotorDesc& r = v.rotors[i];
      const double u = dist(gen);
      w[i] = r.w_max * std::sqrt(u);
      const double ct = r.maxThrust();
      f += u * ct * r.axis;
      m += u * (ct * r.position.cross(r.axis) - ct * r.km * r.axis);
    }
    sim.setRotorSpeeds(w);
    const Forces out = sim.evaluate();
    ASSERT_LT((out.rotor_force - f).norm(), 1e-9);
    ASSERT_LT((out.rotor_torque - m).norm(), 1e-9);
  }
}

TEST(SimDynamics, CounterClockwiseRotorYawsTheBodyPositive) {
  VehicleDesc v;
  v.mass = 1.0;
  RotorDesc r;
  r.kf = 1e-5;
  r.km = 0.05;  // CCW seen from above
  r.w_max = 1000.0;
  v.rotors.push_back(r);
  Simulator sim;
  std::string why;
  ASSERT_TRUE(sim.init(v, emptySky(), 1e-3, why)) << why;
  sim.setRotorSpeeds({1000.0});
  const Forces f = sim.evaluate();
  EXPECT_NEAR(f.rotor_force.z(), -10.0, 1e-12);
  EXPECT_NEAR(f.rotor_torque.z(), 0.5, 1e-12);
  EXPECT_NEAR(f.rotor_torque.head<2>().norm(), 0.0, 1e-15);
}

TEST(SimDynamics, RotorFailureRemovesThrustFromItsTime) {
  const VehicleDesc v = paperHexarotor();
  EnvironmentDesc env = emptySky();
  env.failures.push_back({2, 0.5, 0.0});
  env.failures.push_back({4, 0.5, 0.5});
  Simulator sim;
  std::string why;
  ASSERT_TRUE(sim.init(v, env, 1e-3, why)) << why;
  const double u_h = hoverCommand(v);
  startAt(sim, Vec3d(0.0, 0.0, -20.0), u_h);
  for (int k = 0; k < 500; ++k) {
    sim.step(uniform(u_h, 6));
  }
  EXPECT_NEAR(sim.time(), 0.5, 1e-12);
  EXPECT_GT(sim.rotorThrust(2), 14.0);
  EXPECT_LT(sim.state().rates.norm(), 1e-9);
  sim.step(uniform(u_h, 6));
  EXPECT_EQ(sim.rotorThrust(2), 0.0);
  EXPECT_NEAR(sim.rotorThrust(4) / sim.rotorThrust(0), 0.5, 1e-12);
  EXPECT_EQ(sim.rotorEfficiency(2), 0.0);
  EXPECT_GT(sim.forces().angular_acceleration.norm(), 1.0);  // upset by the lost rotor
  EXPECT_GT(sim.forces().acceleration.z(), 1.0);             // and sinking
}

// A step starts from the rotor wrench its predecessor ended on instead of recomputing it: that must
// be the wrench of the speeds at the step's start with the efficiencies in force during the step,
// through random commands, speeds set from outside, and efficiency changes.
TEST(SimDynamics, KeptRotorWrenchIsThatOfTheSpeedsAndEfficienciesInForce) {
  const VehicleDesc v = paperHexarotor();
  EnvironmentDesc env = emptySky();
  env.failures.push_back({2, 0.3, 0.5});
  env.failures.push_back({2, 0.7, 0.0});
  env.failures.push_back({5, 1.1, 0.8});
  Simulator sim;
  std::string why;
  ASSERT_TRUE(sim.init(v, env, 1e-3, why)) << why;
  startAt(sim, Vec3d(0.0, 0.0, -50.0), hoverCommand(v));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 1500; ++k) {
    std::array<double, kMaxRotors> w{};
    for (int i = 0; i < 6; ++i) {
      w[static_cast<size_t>(i)] = sim.rotorSpeed(i);
    }
    if (k % 100 == 50) {  // speeds set from outside
      for (int i = 0; i < 6; ++i) {
        w[static_cast<size_t>(i)] *= 0.9;
      }
      sim.setRotorSpeeds(w);
    }
    Commands c{};
    for (int i = 0; i < 6; ++i) {
      c[static_cast<size_t>(i)] = u(rng);
    }
    sim.step(c);
    Vec3d force = Vec3d::Zero();
    for (size_t i = 0; i < 6; ++i) {
      const RotorDesc& r = v.rotors[i];
      force += (sim.rotorEfficiency(static_cast<int>(i)) * r.kf * w[i] * std::fabs(w[i])) * r.axis;
    }
    ASSERT_LT((sim.forces().rotor_force - force).norm(), 1e-9) << "step " << k;
  }
  EXPECT_EQ(sim.rotorEfficiency(2), 0.0);
  EXPECT_EQ(sim.rotorEfficiency(5), 0.8);
}

TEST(SimDynamics, RefusesInvalidDescriptionsWithAClearMessage) {
  const VehicleDesc good = paperHexarotor();
  const EnvironmentDesc env;
  std::string why;
  EXPECT_TRUE(Simulator::checkSetup(good, env, 1e-3, why)) << why;

  auto expectError = [&](VehicleDesc v, EnvironmentDesc e, double dt, const std::string& part) {
    std::string err;
    EXPECT_FALSE(Simulator::checkSetup(v, e, dt, err));
    EXPECT_NE(err.find(part), std::string::npos) << "got: " << err;
    // init refuses the same setup with the same message and stays uninitialized.
    Simulator sim;
    std::string init_err;
    EXPECT_FALSE(sim.init(v, e, dt, init_err));
    EXPECT_EQ(init_err, err);
    EXPECT_FALSE(sim.initialized());
  };
  VehicleDesc v = good;
  v.mass = 0.0;
  expectError(v, env, 1e-3, "mass");
  v = good;
  v.mass = std::numeric_limits<double>::quiet_NaN();
  expectError(v, env, 1e-3, "mass");
  v = good;
  v.inertia(0, 0) = -1.0;
  expectError(v, env, 1e-3, "positive definite");
  v = good;
  v.inertia = Vec3d(1.0, 1.0, 5.0).asDiagonal();
  expectError(v, env, 1e-3, "triangle");
  v = good;
  v.inertia(0, 1) = 0.01;
  expectError(v, env, 1e-3, "symmetric");
  v = good;
  v.rotors[3].axis = Vec3d(0.0, 0.0, -2.0);
  expectError(v, env, 1e-3, "rotor 3: axis");
  v = good;
  v.rotors[0].w_min = 2.0 * v.rotors[0].w_max;
  expectError(v, env, 1e-3, "rotor 0: w_min");
  v = good;
  v.rotors.clear();
  expectError(v, env, 1e-3, "rotor count");
  v = good;
  v.rotors.resize(13, good.rotors[0]);
  expectError(v, env, 1e-3, "rotor count");
  expectError(good, env, 0.0, "time step");
  expectError(good, env, std::numeric_limits<double>::quiet_NaN(), "time step");

  EnvironmentDesc e = env;
  e.failures.push_back({6, 1.0, 0.0});
  expectError(good, e, 1e-3, "failure 0");
  e = env;
  e.walls.push_back(Wall{});
  e.walls[0].normal = Vec3d(-1.0, 0.0, 1.0).normalized();
  expectError(good, e, 1e-3, "wall 0");
  e.walls[0].normal = Vec3d(-1.0, 0.0, 0.0);
  e.walls[0].stiffness = 1e8;
  expectError(good, e, 1e-3, "too stiff");
  e = env;
  e.wind.turbulence.length.x() = 0.0;
  expectError(good, e, 1e-3, "scale lengths");
  e = env;
  e.wind.gusts.push_back({1.0, 0.0, Vec3d(1.0, 0.0, 0.0)});
  expectError(good, e, 1e-3, "gust 0");
  e = env;
  e.noise.rate = -1.0;
  expectError(good, e, 1e-3, "noise");
}

TEST(SimDynamics, NonFiniteStateInputsAreSanitised) {
  Simulator sim;
  std::string why;
  ASSERT_TRUE(sim.init(paperHexarotor(), emptySky(), 1e-3, why)) << why;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  sim.setExternalWrench(Vec3d(nan, 0.0, 0.0), Vec3d(0.0, nan, 0.0));
  std::array<double, kMaxRotors> w{};
  w.fill(nan);
  w[1] = 1e9;
  sim.setRotorSpeeds(w);
  EXPECT_EQ(sim.rotorSpeed(0), 0.0);
  EXPECT_EQ(sim.rotorSpeed(1), sim.vehicle().rotors[1].w_max);
  sim.step(Commands{});
  EXPECT_TRUE(sim.state().position.allFinite());
  EXPECT_TRUE(sim.forces().external_force.isZero());
}

TEST(SimDynamics, StepsOnlyOnceInitializedAndARefusedInitKeepsTheSetup) {
  Simulator sim;
  EXPECT_FALSE(sim.initialized());
  sim.step(uniform(1.0, 6));
  EXPECT_EQ(sim.steps(), 0u);
  EXPECT_EQ(sim.time(), 0.0);

  std::string why;
  ASSERT_TRUE(sim.init(paperHexarotor(), emptySky(), 2e-3, why)) << why;
  EXPECT_TRUE(sim.initialized());
  EXPECT_EQ(sim.rotorCount(), 6);
  sim.step(Commands{});
  EXPECT_EQ(sim.steps(), 1u);
  EXPECT_DOUBLE_EQ(sim.time(), 2e-3);

  // A refused setup leaves the running simulation exactly as it was.
  const State before = sim.state();
  VehicleDesc bad = paperHexarotor();
  bad.mass = -1.0;
  EXPECT_FALSE(sim.init(bad, emptySky(), 1e-3, why));
  EXPECT_NE(why.find("mass"), std::string::npos) << why;
  EXPECT_TRUE(sim.initialized());
  EXPECT_EQ(sim.steps(), 1u);
  EXPECT_DOUBLE_EQ(sim.dt(), 2e-3);
  EXPECT_EQ(sim.state().position, before.position);
  EXPECT_EQ(sim.vehicle().mass, paperHexarotor().mass);
}
