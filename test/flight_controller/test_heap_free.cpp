// No heap allocation in the control loop, watched three ways in this binary:
// - global operator new is replaced by a counting version (support/alloc_counter.cpp);
// - so is the C allocator (malloc, calloc, realloc, aligned_alloc, posix_memalign, ...), which is
//   where Eigen allocates (under ASan through the sanitizer's allocation hook instead);
// - the library is a test-only build with EIGEN_RUNTIME_NO_MALLOC (see CMakeLists.txt), and the
//   flight runs with Eigen's heap forbidden, so any Eigen allocation there stops the test with
//   Eigen's assertion (support/eigen_heap_guard.hpp).
// After init() neither count may move across arming, takeoff, a flight with an in-flight strategy
// change, a setpoint change and a gain change (both pushed into the modules inside update()), and
// landing.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdint>
#include <cstdlib>
#include <memory>

#include "fullact/flight_controller/FlightController.hpp"
#include "rigid_body.hpp"
#include "support/alloc_counter.hpp"

using namespace fullact;

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "this test must be built with EIGEN_RUNTIME_NO_MALLOC (see CMakeLists.txt)"
#endif

namespace {

// Called through volatile pointers: the compiler may drop an allocation whose result is only freed.
void* (*volatile g_malloc)(std::size_t) = &std::malloc;
void* (*volatile g_calloc)(std::size_t, std::size_t) = &std::calloc;
void* (*volatile g_realloc)(void*, std::size_t) = &std::realloc;
void* (*volatile g_aligned_alloc)(std::size_t, std::size_t) = &std::aligned_alloc;
int (*volatile g_posix_memalign)(void**, std::size_t, std::size_t) = &posix_memalign;
void (*volatile g_free)(void*) = &std::free;

// Eigen's heap forbidden within a scope (the flag is global in Eigen).
class EigenHeapForbidden {
 public:
  EigenHeapForbidden() { Eigen::internal::set_is_malloc_allowed(false); }
  ~EigenHeapForbidden() { Eigen::internal::set_is_malloc_allowed(true); }
  EigenHeapForbidden(const EigenHeapForbidden&) = delete;
  EigenHeapForbidden& operator=(const EigenHeapForbidden&) = delete;
};

}  // namespace

TEST(FlightControllerHeap, CounterWorks) {
  test::ScopedAllocationCount count;
  void* p = ::operator new(8);  // a direct call: a new-expression may be elided
  ::operator delete(p);
  EXPECT_EQ(count.count(), 1u);
}

// Each entry point of the C allocator is seen once; a new-expression of an over-aligned type goes
// through the counted aligned operator new.
TEST(FlightControllerHeap, MallocCounterSeesEveryEntryPoint) {
  if (!test::mallocCountingAvailable()) {
    GTEST_SKIP() << "no way to count the C allocator on this platform";
  }
  test::ScopedAllocationCount count;
  void* a = g_malloc(24);
  EXPECT_EQ(count.mallocCount(), 1u);
  void* b = g_calloc(3, 8);
  EXPECT_EQ(count.mallocCount(), 2u);
  a = g_realloc(a, 4096);
  EXPECT_EQ(count.mallocCount(), 3u);
  void* c = g_aligned_alloc(64, 128);
  EXPECT_EQ(count.mallocCount(), 4u);
  void* d = nullptr;
  ASSERT_EQ(g_posix_memalign(&d, 64, 128), 0);
  EXPECT_EQ(count.mallocCount(), 5u);
  for (void* p : {a, b, c, d}) {
    ASSERT_NE(p, nullptr);
    g_free(p);
  }
  EXPECT_EQ(count.count(), 0u);  // no operator new among them
  struct alignas(64) Wide {
    float v[16];
  };
  auto wide = std::make_unique<Wide>();
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(wide.get()) % 64, 0u);
  EXPECT_EQ(count.count(), 1u);
}

// The guard is live: a dynamic-size Eigen matrix built where the heap is forbidden stops the
// program with Eigen's message; where the heap is allowed it is fine.
TEST(FlightControllerHeapDeathTest, EigenGuardStopsAHeapMatrix) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(
      {
        EigenHeapForbidden forbid;
        Eigen::MatrixXf m(8, 8);
        m.setZero();
      },
      "Eigen assertion failed: .*is_malloc_allowed");
  Eigen::MatrixXf allowed(8, 8);
  allowed.setOnes();
  EXPECT_EQ(allowed.sum(), 64.f);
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

  std::size_t news = 0;
  std::size_t mallocs = 0;
  uint64_t t = 1000;
  bool strategy_switched = false;
  {
    EigenHeapForbidden forbid;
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
        strategy_switched = fc->output().attitude_sp.strategy == AttitudeStrategy::MinimumTilt;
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
    news = count.count();
    mallocs = count.mallocCount();
  }
  EXPECT_TRUE(strategy_switched);                 // the in-flight change was taken up
  EXPECT_EQ(fc->state(), FlightState::Disarmed);  // landed and disarmed itself
  EXPECT_EQ(news, 0u) << "operator new calls in the control loop";
  if (test::mallocCountingAvailable()) {
    EXPECT_EQ(mallocs, 0u) << "C allocator calls in the control loop";
  }
}

// Every flight mode, its failsafes and the mode-side entry points (sticks, offboard setpoints, a
// mission upload, vehicle commands), flown with the heap watched.
TEST(FlightControllerHeap, NoAllocationInAnyMode) {
  auto params = std::make_unique<ParameterStore>();
  ASSERT_TRUE(test::loadAirframe(*params, "paper_hexa.params"));
  auto fc = std::make_unique<FlightController>(*params);
  ASSERT_TRUE(fc->init().ok);
  test::RigidBody body;
  body.fromParameters(*params);
  MissionItem mission[3];
  mission[0].position = Vec3(2.f, 0.f, -3.f);
  mission[1].position = Vec3(2.f, 2.f, -3.f);
  mission[1].hold_time = 0.5f;
  mission[2].command = NavCommand::Land;

  std::size_t news = 0;
  std::size_t mallocs = 0;
  uint64_t t = 1000;
  std::array<bool, 20> entered{};
  {
    EigenHeapForbidden forbid;
    test::ScopedAllocationCount count;
    ManualControlSetpoint sticks;
    TrajectorySetpoint offboard;
    offboard.position = Vec3(0.f, 1.f, -3.f);
    bool sticks_lost = false;
    auto fly = [&](int steps, float pitch) {
      for (int k = 0; k < steps; ++k, t += 1000) {
        if (k % 20 == 0) {
          sticks.timestamp_us = t;
          sticks.pitch = pitch;
          if (!sticks_lost) fc->setManualControl(sticks);
          fc->setOffboardSetpoint(offboard, t);
        }
        body.step(fc->effectiveness(), fc->update(t, body.state()), 1e-3);
        entered[static_cast<size_t>(fc->navState())] = true;
      }
    };
    auto mode = [&](NavState m) {
      const Result r = fc->setMode(m);
      EXPECT_TRUE(r.ok) << toString(m) << ": " << r.message;
    };
    ASSERT_TRUE(fc->arm().ok);
    fly(500, 0.f);
    ASSERT_TRUE(fc->takeoff().ok);
    fly(8000, 0.f);
    for (NavState m : {NavState::Posctl, NavState::Altctl, NavState::Stabilized, NavState::Manual,
                       NavState::Offboard}) {
      mode(m);
      fly(2000, 0.2f);
      mode(NavState::AutoLoiter);
      fly(2000, 0.f);
    }
    ASSERT_TRUE(fc->setMission(mission, 2).ok);
    mode(NavState::AutoMission);
    fly(8000, 0.f);
    ASSERT_TRUE(fc->command(vehicle_command::reposition(Vec3(0.f, 0.f, -4.f))).ok);
    fly(4000, 0.f);
    ASSERT_TRUE(fc->command(vehicle_command::returnToLaunch()).ok);
    fly(3000, 0.f);
    mode(NavState::Posctl);
    sticks_lost = true;  // manual control lost: Hold, then Land
    fly(60000, 0.f);
    ASSERT_TRUE(fc->setMission(mission, 3).ok);  // a new upload while landed
    news = count.count();
    mallocs = count.mallocCount();
  }
  for (NavState m : kNavStates) {
    if (m == NavState::Acro) continue;  // refused
    EXPECT_TRUE(entered[static_cast<size_t>(m)]) << toString(m) << " never flown";
  }
  EXPECT_EQ(fc->state(), FlightState::Disarmed);  // the failsafe landed and disarmed
  EXPECT_EQ(news, 0u) << "operator new calls in the control loop";
  if (test::mallocCountingAvailable()) {
    EXPECT_EQ(mallocs, 0u) << "C allocator calls in the control loop";
  }
}
