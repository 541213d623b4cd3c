// FlightController::setFailedRotors: the allocation never commands a failed rotor, the lateral
// table is rebuilt for the remaining rotors one cell per update (a bounded number of updates, each
// doing at most one LP), with no lateral thrust allowed meanwhile, and a CA_* change on the ground
// takes the same incremental path instead of running the whole table inside one update().
#include <gtest/gtest.h>

#include "fullact/control_allocation/AttainableThrust.hpp"
#include "fullact/flight_controller/FlightController.hpp"
#include "rigid_body.hpp"

using namespace fullact;

namespace {

struct Flight {
  explicit Flight(const char* airframe) : fc(params) {
    EXPECT_TRUE(test::loadAirframe(params, airframe)) << airframe;
    body.fromParameters(params);
    EXPECT_TRUE(fc.init().ok);
  }
  const FlightControllerOutput& step() {
    const FlightControllerOutput& out = fc.update(t_us, body.state());
    body.step(fc.effectiveness(), out, 1e-3);
    t_us += 1000;
    return out;
  }
  ParameterStore params;
  FlightController fc;
  test::RigidBody body;
  uint64_t t_us{1000000};
};

}  // namespace

TEST(RotorFailure, FailedRotorIsNeverCommandedAndTheTableIsRebuiltInBoundedSteps) {
  Flight f("omni_octo.params");
  EXPECT_TRUE(f.fc.lateralLimitComplete());
  EXPECT_FALSE(f.fc.setFailedRotors(1u << 8));  // past CA_ROTOR_COUNT
  f.body.position = Eigen::Vector3d(0.0, 0.0, -5.0);
  ASSERT_TRUE(f.fc.arm().ok);
  ASSERT_TRUE(f.fc.startInAir(f.body.state()).ok);
  TrajectorySetpoint sp;
  sp.position = Vec3(0.5f, 0.f, -5.f);
  sp.yaw = 0.f;
  f.fc.setSetpoint(sp);
  for (int k = 0; k < 500; ++k) {
    (void)f.step();
  }
  ASSERT_TRUE(f.fc.setFailedRotors(1u << 3).ok);
  EXPECT_EQ(f.fc.failedRotors(), 1u << 3);
  EXPECT_TRUE(f.fc.effectiveness().fullyActuated());
  EXPECT_FALSE(f.fc.lateralLimitComplete());
  int rebuilding = 0;
  for (int k = 0; k < 3000; ++k) {
    const FlightControllerOutput& out = f.step();
    EXPECT_EQ(out.u[3], 0.f) << "update " << k;
    if (out.flags & kFcLimitRebuilding) {
      ++rebuilding;
      // While the table is being rebuilt no lateral thrust is allowed (from the first attitude
      // update after the failure on: the attitude loop runs every 4th update).
      EXPECT_EQ(f.fc.lateralLimit().minOverDirections(0.5f), 0.f);
      if (k >= 4) {
        EXPECT_LT(out.thrust_sp.thrust_body.head<2>().norm(), 1e-5f)
            << "update " << k;  // (round-off)
      }
    }
  }
  // One cell per update: the rebuild took exactly as many updates as the table has cells.
  EXPECT_TRUE(f.fc.lateralLimitComplete());
  EXPECT_EQ(rebuilding, LateralLimitBuilder::kCells - 1);
  EXPECT_GT(f.fc.lateralLimit().maxLateral(0.3f, 0.4f), 0.f);
  EXPECT_LT((f.body.position - Eigen::Vector3d(0.5, 0.0, -5.0)).norm(), 0.5);
}

TEST(RotorFailure, UnderactuatedAfterAFailureHasAZeroTableAtOnce) {
  Flight f("paper_hexa.params");
  ASSERT_TRUE(f.fc.setFailedRotors(1u << 0).ok);
  EXPECT_FALSE(f.fc.effectiveness().fullyActuated());
  const FlightControllerOutput& out = f.step();
  EXPECT_TRUE(f.fc.lateralLimitComplete());
  EXPECT_FALSE(out.flags & kFcLimitRebuilding);
  EXPECT_TRUE(out.flags & kFcUnderactuated);
  EXPECT_EQ(f.fc.lateralLimit().maxLateral(0.f, 0.5f), 0.f);
  ASSERT_TRUE(f.fc.setFailedRotors(0).ok);
  EXPECT_TRUE(f.fc.effectiveness().fullyActuated());
}

// A geometry change on the ground rebuilds the table incrementally too: the update that applies it
// runs at most one LP, and the table is complete after as many updates as it has cells.
TEST(RotorFailure, GeometryChangeOnTheGroundRebuildsIncrementally) {
  Flight f("paper_hexa.params");
  ASSERT_TRUE(f.fc.lateralLimitComplete());
  const float before = f.fc.lateralLimit().maxLateral(0.f, 0.5f);
  ASSERT_TRUE(f.params.setFloat(ParamId::CA_ROTOR0_CT, 20.f).ok);
  ASSERT_TRUE(f.fc.setFailedRotors(1u << 1).ok);
  const FlightControllerOutput& first = f.step();
  EXPECT_TRUE(first.flags & kFcLimitRebuilding);
  EXPECT_EQ(f.fc.failedRotors(), 0u);  // a new geometry: every rotor again
  EXPECT_EQ(f.fc.effectiveness().geometry().rotors[0].ct, 20.f);
  int updates = 1;
  while (!f.fc.lateralLimitComplete()) {
    (void)f.step();
    ++updates;
    ASSERT_LE(updates, LateralLimitBuilder::kCells);
  }
  EXPECT_EQ(updates, LateralLimitBuilder::kCells);
  LateralThrustLimit direct;
  ASSERT_TRUE(computeLateralThrustLimit(f.fc.effectiveness(), direct));
  EXPECT_NEAR(f.fc.lateralLimit().maxLateral(0.f, 0.5f), direct.maxLateral(0.f, 0.5f), 1e-5f);
  EXPECT_NE(f.fc.lateralLimit().maxLateral(0.f, 0.5f), before);
}

// The board's motor report reaches the allocation through the failure detector: not before
// FA_FD_DELAY has passed, then with kFcRotorFailed, and a report past the rotor count changes
// nothing.
TEST(RotorFailure, AReportedRotorLeavesTheAllocationAfterTheDetectionDelay) {
  Flight f("omni_octo.params");
  ASSERT_TRUE(f.params.set(ParamId::FA_FD_DELAY, 0.05f).ok);
  f.body.position = Eigen::Vector3d(0.0, 0.0, -5.0);
  ASSERT_TRUE(f.fc.arm().ok);
  ASSERT_TRUE(f.fc.startInAir(f.body.state()).ok);
  for (int k = 0; k < 200; ++k) {
    (void)f.step();
  }
  f.fc.reportRotorFailures(1u << 5);
  for (int k = 0; k < 50; ++k) {  // 0 .. 49 ms after the report
    const FlightControllerOutput& out = f.step();
    EXPECT_EQ(f.fc.failedRotors(), 0u) << "update " << k;
    EXPECT_EQ(out.flags & kFcRotorFailed, 0u);
  }
  const FlightControllerOutput& out = f.step();  // 50 ms
  EXPECT_EQ(f.fc.failedRotors(), 1u << 5);
  EXPECT_NE(out.flags & kFcRotorFailed, 0u);
  EXPECT_EQ(out.u[5], 0.f);
  f.fc.reportRotorFailures(1u << 9);  // the octorotor has rotors 0..7: refused, nothing changes
  for (int k = 0; k < 100; ++k) {
    (void)f.step();
  }
  EXPECT_EQ(f.fc.failedRotors(), 1u << 5);
}

// The failure flight (FA_FAIL_MODE 1) on the paper hexarotor also stops the rotor opposite the
// failed one (zero torque needs it at 0); switching the mode re-applies the failure at once, and
// clearing the failure brings every rotor back. A fully actuated remainder (the octorotor above)
// stops nothing and flies its strategy.
TEST(RotorFailure, TheFailureFlightStopsTheOppositeRotorAndFollowsItsMode) {
  Flight f("paper_hexa.params");
  ASSERT_TRUE(f.fc.setFailedRotors(1u << 1).ok);
  EXPECT_EQ(f.fc.failedRotors(), (1u << 1) | (1u << 4));
  EXPECT_NEAR(f.fc.effectiveness().uMin()(0), 0.0225f, 1e-6f);  // the others keep their idle
  ASSERT_TRUE(f.params.set(ParamId::FA_FAIL_MODE, 0.f).ok);
  (void)f.step();
  EXPECT_EQ(f.fc.failedRotors(), 1u << 1);
  ASSERT_TRUE(f.params.set(ParamId::FA_FAIL_MODE, 1.f).ok);
  (void)f.step();
  EXPECT_EQ(f.fc.failedRotors(), (1u << 1) | (1u << 4));
  ASSERT_TRUE(f.fc.setFailedRotors(0).ok);
  EXPECT_EQ(f.fc.failedRotors(), 0u);
  EXPECT_TRUE(f.fc.effectiveness().fullyActuated());
}
