// No heap allocation in the control loop: global operator new/delete are replaced in this binary by
// counting versions (support/alloc_counter.cpp); after init() the count must not move across many
// updates, including a parameter change in flight (which is pushed into the modules inside
// update()).
#include <gtest/gtest.h>

#include <memory>

#include "fullact/flight_controller/FlightController.hpp"
#include "rigid_body.hpp"
#include "support/alloc_counter.hpp"

using namespace fullact;

TEST(FlightControllerHeap, CounterWorks) {
  test::ScopedAllocationCount count;
  void* p = ::operator new(8);  // a direct call: a new-expression may be elided
  ::operator delete(p);
  EXPECT_EQ(count.count(), 1u);
}

TEST(FlightControllerHeap, NoAllocationAfterInit) {
  // The big objects live on the heap, allocated before counting starts.
  auto params = std::make_unique<ParameterStore>();
  ASSERT_TRUE(test::loadAirframe(*params, "paper_hexa.params"));
  auto fc = std::make_unique<FlightController>(*params);
  ASSERT_TRUE(fc->init().ok);
  test::RigidBody body;
  body.fromParameters(*params);
  ParamId att_mode{};
  ASSERT_TRUE(findParam("FA_ATT_MODE", &att_mode));

  std::size_t allocations = 0;
  uint64_t t = 1000;
  {
    test::ScopedAllocationCount count;
    ASSERT_TRUE(fc->arm().ok);
    for (int k = 0; k < 500; ++k, t += 1000)
      body.step(fc->effectiveness(), fc->update(t, body.state()), 1e-3);
    ASSERT_TRUE(fc->takeoff().ok);
    for (int k = 0; k < 20000; ++k, t += 1000) {
      if (k == 8000) {
        ASSERT_TRUE(params->setInt(att_mode, 1).ok);
      }
      if (k == 9000) {
        TrajectorySetpoint sp;
        sp.position = Vec3(1.f, 1.f, -3.f);
        fc->setSetpoint(sp);
      }
      if (k == 12000) {
        ASSERT_TRUE(params->setFloat(ParamId::MC_ROLL_P, 5.f).ok);
      }
      body.step(fc->effectiveness(), fc->update(t, body.state()), 1e-3);
    }
    // It really flew the whole cascade: at the setpoint before landing.
    EXPECT_LT((body.position - Eigen::Vector3d(1, 1, -3)).norm(), 0.1);
    ASSERT_TRUE(fc->land().ok);
    for (int k = 0; k < 12000; ++k, t += 1000)
      body.step(fc->effectiveness(), fc->update(t, body.state()), 1e-3);
    allocations = count.count();
  }
  EXPECT_EQ(allocations, 0u) << "heap allocations in the control loop";
  EXPECT_EQ(fc->state(), FlightState::Disarmed);  // landed and disarmed itself
}
