// No heap allocation in the control loop: global operator new/delete are replaced in this binary by
// counting versions; after init() the count must not move across many updates, including a
// parameter change in flight (which is pushed into the modules inside update()).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "fullact/flight_controller/FlightController.hpp"
#include "rigid_body.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(n == 0 ? 1 : n);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace fullact;

TEST(FlightControllerHeap, CounterWorks) {
  const long before = g_allocations.load();
  int* p = new int(3);
  EXPECT_EQ(g_allocations.load(), before + 1);
  delete p;
}

TEST(FlightControllerHeap, NoAllocationAfterInit) {
  auto* params = new ParameterStore();  // the big objects live on the heap, allocated before
  ASSERT_TRUE(test::loadAirframe(*params, "paper_hexa.params"));
  auto* fc = new FlightController(*params);
  ASSERT_TRUE(fc->init().ok);
  test::RigidBody body;
  body.fromParameters(*params);
  ParamId att_mode{};
  ASSERT_TRUE(findParam("FA_ATT_MODE", &att_mode));

  const long before = g_allocations.load();
  uint64_t t = 1000;
  ASSERT_TRUE(fc->arm().ok);
  for (int k = 0; k < 500; ++k, t += 1000) body.step(fc->effectiveness(), fc->update(t, body.state()), 1e-3);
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
  for (int k = 0; k < 12000; ++k, t += 1000) body.step(fc->effectiveness(), fc->update(t, body.state()), 1e-3);
  const long after = g_allocations.load();
  EXPECT_EQ(after, before) << "heap allocations in the control loop";
  EXPECT_EQ(fc->state(), FlightState::Disarmed);  // landed and disarmed itself
  delete fc;
  delete params;
}
