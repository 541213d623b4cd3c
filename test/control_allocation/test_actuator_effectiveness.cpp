// ActuatorEffectivenessRotors: from the store to effectiveness and lateral table, change detection
// of the geometry parameters only, and a refused geometry that changes nothing.
#include <gtest/gtest.h>

#include "fullact/control_allocation/ActuatorEffectivenessRotors.hpp"
#include "fullact/control_allocation/AttainableThrust.hpp"
#include "param_file.hpp"

using namespace fullact;

namespace {
ParameterStore paperHexa() {
  ParameterStore store;
  const auto r = board::loadParamFile(
      store, std::string(FULLACT_SOURCE_DIR) + "/boards/airframes/paper_hexa.params");
  EXPECT_TRUE(r.ok) << r.error;
  return store;
}
}  // namespace

TEST(ActuatorEffectivenessRotors, LoadsGeometryEffectivenessAndTable) {
  const ParameterStore store = paperHexa();
  ActuatorEffectivenessRotors a;
  ASSERT_TRUE(a.load(store));
  EXPECT_EQ(a.effectiveness().rotorCount(), 6);
  EXPECT_TRUE(a.effectiveness().fullyActuated());
  ASSERT_TRUE(a.lateralLimit().isTable());
  // The table holds the exact LP values at its grid points (direction 0, normal thrust 0.5).
  EXPECT_FLOAT_EQ(a.lateralLimit().maxLateral(0.f, 0.5f),
                  attainableLateralThrust(a.effectiveness(), 0.f, 0.5f));
  EXPECT_FALSE(a.geometryChanged(store));
}

TEST(ActuatorEffectivenessRotors, OnlyGeometryParametersCountAsAChange) {
  ParameterStore store = paperHexa();
  ActuatorEffectivenessRotors a;
  ASSERT_TRUE(a.load(store));
  ASSERT_TRUE(store.setFloat(ParamId::MC_ROLL_P, 5.f));
  ASSERT_TRUE(store.setInt(ParamId::CA_METHOD, 0));
  EXPECT_FALSE(a.geometryChanged(store));
  ASSERT_TRUE(store.setFloat(ParamId::CA_ROTOR3_KM, -0.04f));
  EXPECT_TRUE(a.geometryChanged(store));
  ASSERT_TRUE(a.load(store));
  EXPECT_FALSE(a.geometryChanged(store));
  ASSERT_TRUE(store.setInt(ParamId::CA_R_REV, 1));
  EXPECT_TRUE(a.geometryChanged(store));
}

TEST(ActuatorEffectivenessRotors, ARefusedGeometryChangesNothing) {
  ParameterStore store = paperHexa();
  ActuatorEffectivenessRotors a;
  ASSERT_TRUE(a.load(store));
  const float before = a.lateralLimit().maxLateral(1.f, 0.6f);
  ASSERT_TRUE(store.setInt(ParamId::CA_ROTOR_COUNT, 0));
  EXPECT_FALSE(a.load(store));
  EXPECT_EQ(a.effectiveness().rotorCount(), 6);
  EXPECT_FLOAT_EQ(a.lateralLimit().maxLateral(1.f, 0.6f), before);
  EXPECT_TRUE(a.geometryChanged(store));  // still to be loaded
}
