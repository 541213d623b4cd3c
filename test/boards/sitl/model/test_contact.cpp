// Ground and wall contact of the SITL model.
#include <gtest/gtest.h>

#include "sim_test_util.hpp"

using namespace simtest;

TEST(SimGround, RestsOnTheGroundLiftsOffAndLands) {
  const VehicleDesc v = paperHexarotor();
  EnvironmentDesc env;  // ground at z = 0
  Simulator sim;
  std::string why;
  ASSERT_TRUE(sim.init(v, env, 1e-3, why)) << why;
  EXPECT_TRUE(sim.landed());
  const double u_idle = v.rotors[0].minCommand();
  for (int k = 0; k < 2000; ++k) {
    sim.step(uniform(u_idle, 6));
    ASSERT_TRUE(sim.landed());
    ASSERT_EQ(sim.state().position.z(), 0.0);
    ASSERT_TRUE(sim.state().velocity.isZero());
  }
  // The ground carries what the rotors do not.
  const Forces rest = sim.evaluate();
  double thrust_z = 0.0;
  for (int i = 0; i < 6; ++i) {
    thrust_z += -sim.rotorThrust(i) * v.rotors[static_cast<size_t>(i)].axis.z();
  }
  EXPECT_NEAR(rest.ground_force.z(), -(v.mass * kGravity - thrust_z), 1e-9);
  EXPECT_TRUE(rest.acceleration.isZero());
  EXPECT_NEAR(rest.specific_force.z(), -kGravity, 1e-12);  // a resting accelerometer reads -g

  // Just below hover it stays down.
  const double u_h = hoverCommand(v);
  for (int k = 0; k < 500; ++k) {
    sim.step(uniform(0.99 * u_h, 6));
  }
  EXPECT_TRUE(sim.landed());

  // Above hover it lifts off, climbing from the start.
  int liftoff_step = -1;
  for (int k = 0; k < 2000; ++k) {
    sim.step(uniform(0.7, 6));
    if (liftoff_step < 0 && !sim.landed()) {
      liftoff_step = k;
    }
  }
  ASSERT_GE(liftoff_step, 0);
  EXPECT_LT(liftoff_step, 50);  // as soon as the spinning-up rotors beat the weight
  EXPECT_LT(sim.state().position.z(), -1.0);
  EXPECT_LT(sim.state().velocity.z(), 0.0);

  // Below hover it comes down and stays landed.
  bool touched = false;
  for (int k = 0; k < 20000 && !touched; ++k) {
    sim.step(uniform(0.45, 6));
    touched = sim.landed();
  }
  ASSERT_TRUE(touched);
  EXPECT_GT(sim.touchdownSpeed(), 0.0);
  for (int k = 0; k < 1000; ++k) {
    sim.step(uniform(0.45, 6));
  }
  EXPECT_TRUE(sim.landed());
  EXPECT_EQ(sim.state().position.z(), 0.0);
  EXPECT_TRUE(sim.state().velocity.isZero());
  EXPECT_TRUE(sim.state().rates.isZero());
}

TEST(SimGround, TouchdownLevelsAndKeepsHeading) {
  EnvironmentDesc env;
  Simulator sim;
  std::string why;
  ASSERT_TRUE(sim.init(paperHexarotor(), env, 1e-3, why)) << why;
  State s;
  s.position = Vec3d(3.0, 4.0, -0.05);
  s.velocity = Vec3d(0.5, 0.0, 1.0);
  s.attitude =
      Quatd(Eigen::AngleAxisd(1.0, Vec3d::UnitZ()) * Eigen::AngleAxisd(0.1, Vec3d::UnitX()));
  s.rates = Vec3d(0.2, 0.0, 0.0);
  sim.setState(s);
  EXPECT_FALSE(sim.landed());
  for (int k = 0; k < 200; ++k) {
    sim.step(Commands{});
  }
  ASSERT_TRUE(sim.landed());
  const Mat3d r = sim.state().attitude.toRotationMatrix();
  EXPECT_NEAR(r(2, 2), 1.0, 1e-12);  // level
  EXPECT_NEAR(std::atan2(r(1, 0), r(0, 0)), 1.0, 0.05);
  EXPECT_GT(sim.touchdownSpeed(), 1.0);
}

// The impacts a multirotor does not survive: a touchdown faster than the crash speed (3 m/s: a fall
// from about 0.46 m), or a tilt beyond 90 deg within 0.3 m of the ground. A gentler touchdown, or a
// vehicle upside down high above the ground, is no crash.
TEST(SimGround, ImpactsBeyondTheLimitsAreCrashes) {
  struct Case {
    double height;  // m, start of a free fall from rest
    double roll;    // rad
    bool crashed;
  };
  const Case cases[] = {
      {0.40, 0.0, false},                     // 2.8 m/s at touchdown
      {0.50, 0.0, true},                      // 3.1 m/s
      {2.00, 0.0, true},  {0.20, 2.0, true},  // upside down near the ground
      {0.25, 1.4, false},                     // 80 deg, landing on its side slowly
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.height);
    VehicleDesc v = paperHexarotor();
    v.drag_linear = 0.0;  // a free fall: sqrt(2 g h) at touchdown
    Simulator sim;
    std::string why;
    ASSERT_TRUE(sim.init(v, EnvironmentDesc{}, 1e-3, why)) << why;
    State s;
    s.position = Vec3d(0.0, 0.0, -c.height);
    s.attitude = Quatd(Eigen::AngleAxisd(c.roll, Vec3d::UnitX()));
    sim.setState(s);
    for (int k = 0; k < 1000 && !sim.landed(); ++k) {
      sim.step(Commands{});
    }
    ASSERT_TRUE(sim.landed());
    const Impact& i = sim.impact();
    EXPECT_EQ(i.crashed, c.crashed);
    if (c.crashed) {
      EXPECT_GT(i.time, 0.0);
      EXPECT_LE(i.time, sim.time());
      if (c.roll == 0.0) {
        EXPECT_NEAR(i.vertical_speed, std::sqrt(2.0 * kGravity * c.height), 0.02);
        EXPECT_NEAR(i.vertical_speed, sim.touchdownSpeed(), 1e-12);
      } else {
        EXPECT_NEAR(i.tilt, c.roll, 1e-9);
        EXPECT_NEAR(i.height, c.height, 1e-4);  // at the first step: it starts inside the clearance
      }
    }
  }
  // Upside down but high: no crash until it comes near the ground.
  Simulator sim;
  std::string why;
  EnvironmentDesc env;
  ASSERT_TRUE(sim.init(paperHexarotor(), env, 1e-3, why)) << why;
  State s;
  s.position = Vec3d(0.0, 0.0, -10.0);
  s.attitude = Quatd(Eigen::AngleAxisd(3.0, Vec3d::UnitX()));
  sim.setState(s);
  for (int k = 0; k < 1000; ++k) {
    sim.step(Commands{});
  }
  EXPECT_FALSE(sim.impact().crashed);
  // Limits that make no sense are refused.
  env.ground.crash_speed = 0.0;
  EXPECT_FALSE(sim.init(paperHexarotor(), env, 1e-3, why));
  EXPECT_NE(why.find("crash limits"), std::string::npos) << why;
}

TEST(SimGround, DisabledGroundLetsTheBodyFallThrough) {
  Simulator sim;
  std::string why;
  ASSERT_TRUE(sim.init(paperHexarotor(), emptySky(), 1e-3, why)) << why;
  EXPECT_FALSE(sim.landed());
  for (int k = 0; k < 1000; ++k) {
    sim.step(Commands{});
  }
  EXPECT_GT(sim.state().position.z(), 4.0);
  EXPECT_FALSE(sim.landed());
}

namespace {

// Wall at x = 1 facing -x (free side x < 1), hexarotor hovering at the origin: rod tip at x = 0.6.
EnvironmentDesc wallAhead() {
  EnvironmentDesc env = emptySky();
  Wall w;
  w.point = Vec3d(1.0, 0.0, 0.0);
  w.normal = Vec3d(-1.0, 0.0, 0.0);
  w.stiffness = 5000.0;
  w.damping = 50.0;
  w.friction = 0.3;
  env.walls.push_back(w);
  return env;
}

// Pushing on a rod is unstable in attitude (the contact force turns the body further), so the tests
// hold the attitude with a stiff PD torque, standing in for the controller, plus a feed-forward.
void stepHolding(Simulator& sim, double u, const Vec3d& force, const Vec3d& torque_ff) {
  const Eigen::AngleAxisd err(sim.state().attitude);
  const Vec3d torque = torque_ff - 20.0 * err.angle() * err.axis() - 4.0 * sim.state().rates;
  sim.setExternalWrench(force, torque);
  sim.step(uniform(u, sim.rotorCount()));
}

}  // namespace

TEST(SimWall, NormalForceAndFrictionDirections) {
  const VehicleDesc v = paperHexarotor();
  Simulator sim;
  std::string why;
  ASSERT_TRUE(sim.init(v, wallAhead(), 1e-3, why)) << why;
  State s;
  s.position = Vec3d(0.402, 0.0, -5.0);  // tip 2 mm into the wall
  s.velocity = Vec3d(0.0, 0.5, 0.0);     // sliding along +y
  sim.setState(s);
  ContactInfo c;
  const Forces f = sim.evaluate(&c);
  ASSERT_TRUE(c.in_contact);
  EXPECT_EQ(c.wall, 0);
  EXPECT_NEAR(c.penetration, 0.002, 1e-12);
  EXPECT_NEAR(c.normal_force, 10.0, 1e-9);
  EXPECT_LT((f.contact_force - Vec3d(-10.0, -3.0, 0.0)).norm(), 1e-9);
  EXPECT_LT((c.friction_force - Vec3d(0.0, -3.0, 0.0)).norm(), 1e-9);
  // Applied at the rod tip (0.6, 0, 0): r x F = (0, 0, 0.6 * -3).
  EXPECT_LT((f.contact_torque - Vec3d(0.0, 0.0, -1.8)).norm(), 1e-9);

  // A yaw rate moves the tip along +y too: friction opposes the tip's motion, not the centre's.
  s.velocity.setZero();
  s.rates = Vec3d(0.0, 0.0, 1.0);
  sim.setState(s);
  sim.evaluate(&c);
  EXPECT_LT(c.friction_force.y(), -2.9);

  // Moving into the wall adds damping; moving out fast never pulls.
  s.rates.setZero();
  s.velocity = Vec3d(0.1, 0.0, 0.0);
  sim.setState(s);
  sim.evaluate(&c);
  EXPECT_NEAR(c.normal_force, 10.0 + 50.0 * 0.1, 1e-9);
  s.velocity = Vec3d(-1.0, 0.0, 0.0);
  sim.setState(s);
  const Forces out = sim.evaluate(&c);
  EXPECT_EQ(c.normal_force, 0.0);
  EXPECT_TRUE(out.contact_force.isZero());

  // Out of reach: nothing.
  s.position.x() = 0.39;
  s.velocity.setZero();
  sim.setState(s);
  sim.evaluate(&c);
  EXPECT_FALSE(c.in_contact);
}

TEST(SimWall, PushedIntoTheWallSettlesAtSpringDeflection) {
  const VehicleDesc v = paperHexarotor();
  const EnvironmentDesc env = wallAhead();
  Simulator sim;
  std::string why;
  ASSERT_TRUE(sim.init(v, env, 1e-3, why)) << why;
  const double u_h = hoverCommand(v);
  startAt(sim, Vec3d(0.0, 0.0, -5.0), u_h);
  const double push = 20.0;
  double deepest = 0.0;
  double impact_speed = 0.0;
  for (int k = 0; k < 20000; ++k) {
    stepHolding(sim, u_h, Vec3d(push, 0.0, 0.0), Vec3d::Zero());
    if (!sim.contact().in_contact) {
      impact_speed = std::max(impact_speed, sim.state().velocity.x());
    }
    deepest = std::max(deepest, sim.contact().penetration);
  }
  const double k = env.walls[0].stiffness;
  ASSERT_TRUE(sim.contact().in_contact);
  EXPECT_NEAR(sim.contact().normal_force / push, 1.0, 0.02);
  EXPECT_NEAR(sim.contact().penetration / (push / k), 1.0, 0.02);
  // Energy bound: k d^2 / 2 <= m v^2 / 2 + F d at the deepest point.
  const double bound =
      (push + std::sqrt(push * push + k * v.mass * impact_speed * impact_speed)) / k;
  EXPECT_GT(impact_speed, 0.5);
  EXPECT_LE(deepest, bound * 1.01);
  // Rod through the centre of mass along the normal: no torque, attitude undisturbed.
  EXPECT_LT(sim.state().attitude.angularDistance(Quatd::Identity()), 1e-6);
  EXPECT_LT(sim.contact().friction_force.norm(), 1e-6);
}

TEST(SimWall, FrictionHoldsAgainstSmallSidewaysForceAndSlidesUnderLargeOne) {
  const VehicleDesc v = paperHexarotor();
  Simulator sim;
  std::string why;
  ASSERT_TRUE(sim.init(v, wallAhead(), 1e-3, why)) << why;
  const double u_h = hoverCommand(v);
  startAt(sim, Vec3d(0.0, 0.0, -5.0), u_h);
  // 30 N into the wall: friction up to 9 N. 3 N sideways is held (creep only), 15 N slides. The
  // friction acts at the rod tip, 0.6 m ahead: the feed-forward yaw torque balances it.
  for (int k = 0; k < 5000; ++k) {
    stepHolding(sim, u_h, Vec3d(30.0, 3.0, 0.0), Vec3d(0.0, 0.0, 0.6 * 3.0));
  }
  ASSERT_TRUE(sim.contact().in_contact);
  EXPECT_LT(std::fabs(sim.state().velocity.y()), 0.01);
  EXPECT_NEAR(sim.contact().friction_force.y(), -3.0, 0.6);
  for (int k = 0; k < 2000; ++k) {
    stepHolding(sim, u_h, Vec3d(30.0, 15.0, 0.0), Vec3d(0.0, 0.0, 0.6 * 0.3 * 30.0));
  }
  EXPECT_GT(sim.state().velocity.y(), 0.5);
  EXPECT_NEAR(sim.contact().friction_force.y(), -0.3 * sim.contact().normal_force, 0.05);
}
