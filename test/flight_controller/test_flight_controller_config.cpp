// FlightControllerConfig: every module's parameters read from the store and validated as a set; a
// refusal names the parameter, and the defaults of the table are a valid set.
#include <gtest/gtest.h>

#include <string>

#include "fullact/flight_controller/FlightController.hpp"

using namespace fullact;

namespace {
std::string whyRefused(ParameterStore& store) {
  FlightControllerConfig c;
  readParams(store, c);
  const Result r = c.validate();
  return r ? std::string() : std::string(r.message);
}
}  // namespace

TEST(FlightControllerConfig, TheTableDefaultsAreAValidSet) {
  ParameterStore store;
  EXPECT_EQ(whyRefused(store), "");
  EXPECT_TRUE(FlightController::checkParameters(store));
}

TEST(FlightControllerConfig, ReadsEveryModulesValues) {
  ParameterStore store;
  ASSERT_TRUE(store.setFloat(ParamId::MPC_XY_P, 1.3f));
  ASSERT_TRUE(store.setFloat(ParamId::MC_YAW_WEIGHT, 0.7f));
  ASSERT_TRUE(store.setFloat(ParamId::MC_ROLLRATE_K, 2.f));
  ASSERT_TRUE(store.setInt(ParamId::FA_ATT_MODE, 3));
  ASSERT_TRUE(store.setInt(ParamId::CA_PRIO, 2));
  ASSERT_TRUE(store.setFloat(ParamId::FA_POS_LOOP_HZ, 100.f));
  ASSERT_TRUE(store.setFloat(ParamId::MPC_THR_HOVER, 0.4f));
  FlightControllerConfig c;
  readParams(store, c);
  EXPECT_FLOAT_EQ(c.position.pos_p.y(), 1.3f);
  EXPECT_FLOAT_EQ(c.attitude.yaw_weight, 0.7f);
  EXPECT_FLOAT_EQ(c.rate.gain_p.x(), 2.f * store.getFloat(ParamId::MC_ROLLRATE_P));  // K form
  EXPECT_EQ(c.attitude_setpoint.strategy, AttitudeStrategy::FixedTilt);
  EXPECT_EQ(c.allocation.priority, AllocationPriority::TorqueThrustLateral);
  EXPECT_FLOAT_EQ(c.controller.pos_loop_hz, 100.f);
  // One hover thrust for every module that uses it.
  EXPECT_FLOAT_EQ(c.position.hover_thrust, 0.4f);
  EXPECT_FLOAT_EQ(c.thrust_setpoint.hover_thrust, 0.4f);
  EXPECT_FLOAT_EQ(c.commander.land_detector.hover_thrust, 0.4f);
}

TEST(FlightControllerConfig, ARefusalNamesTheParameter) {
  struct Case {
    ParamId id;
    float value;
    const char* named;
  };
  // Each value lies within its own table range; the combination with the defaults is refused.
  const Case cases[] = {
      {ParamId::MPC_THR_HOVER, 0.1f, "MPC_THR_HOVER"},  // below MPC_THR_MIN 0.12
      {ParamId::MPC_THR_MIN, 0.5f, "MPC_THR_HOVER"},    // not below the hover thrust 0.5
      {ParamId::MPC_XY_VEL_P_ACC, 0.f, "MPC_XY_VEL_P_ACC"},
  };
  for (const Case& k : cases) {
    ParameterStore store;
    ASSERT_TRUE(store.set(k.id, k.value)) << paramMeta(k.id).name;
    const std::string why = whyRefused(store);
    EXPECT_NE(why.find(k.named), std::string::npos) << paramMeta(k.id).name << ": " << why;
    EXPECT_FALSE(FlightController::checkParameters(store));
  }
}
