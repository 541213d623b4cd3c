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
  // The table holds the LP values at its grid points (direction 0, normal thrust 0.5), to one step
  // of its 16-bit storage.
  EXPECT_NEAR(a.lateralLimit().maxLateral(0.f, 0.5f),
              attainableLateralThrust(a.effectiveness(), 0.f, 0.5f), a.lateralLimit().resolution());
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

namespace {
ParameterStore airframe(const char* file) {
  ParameterStore store;
  const auto r =
      board::loadParamFile(store, std::string(FULLACT_SOURCE_DIR) + "/boards/airframes/" + file);
  EXPECT_TRUE(r.ok) << r.error;
  return store;
}
}  // namespace

// A failed rotor leaves the effectiveness (zero column and range, so the allocation cannot use it),
// the units stay the intact airframe's, and the rank is that of the rest: the paper hexarotor
// without one rotor is no longer fully actuated, the omnidirectional octorotor still is.
TEST(ActuatorEffectivenessRotors, FailedRotorsLeaveTheEffectiveness) {
  for (const char* file : {"paper_hexa.params", "omni_octo.params"}) {
    const ParameterStore store = airframe(file);
    ActuatorEffectivenessRotors a;
    ASSERT_TRUE(a.load(store));
    const Effectiveness intact = a.effectiveness();
    ASSERT_TRUE(a.setFailedRotors(1u << 2));
    const Effectiveness& e = a.effectiveness();
    EXPECT_EQ(e.failedRotors(), 1u << 2);
    EXPECT_EQ(e.matrix().col(2).cwiseAbs().maxCoeff(), 0.f) << file;
    EXPECT_EQ(e.uMin()(2), 0.f);
    EXPECT_EQ(e.uMax()(2), 0.f);
    EXPECT_EQ(e.pseudoInverse().row(2).cwiseAbs().maxCoeff(), 0.f) << file;
    EXPECT_EQ(e.maxThrust(), intact.maxThrust());
    EXPECT_EQ(e.armLength(), intact.armLength());
    for (int i = 0; i < e.rotorCount(); ++i) {
      if (i != 2) {
        EXPECT_EQ(e.matrix().col(i), intact.matrix().col(i)) << file << " rotor " << i;
      }
    }
    EXPECT_EQ(e.fullyActuated(), std::string(file) == "omni_octo.params") << file;
    // Restored: the intact airframe again.
    ASSERT_TRUE(a.setFailedRotors(0));
    EXPECT_EQ(a.effectiveness().matrix(), intact.matrix());
    EXPECT_EQ(a.effectiveness().pseudoInverse(), intact.pseudoInverse());
    EXPECT_EQ(a.effectiveness().rank(), 6);
  }
}

TEST(ActuatorEffectivenessRotors, AMaskPastTheRotorCountIsRefused) {
  const ParameterStore store = airframe("paper_hexa.params");
  ActuatorEffectivenessRotors a;
  EXPECT_FALSE(a.setFailedRotors(1u));  // no geometry yet
  ASSERT_TRUE(a.load(store));
  EXPECT_FALSE(a.setFailedRotors(1u << 6));
  EXPECT_EQ(a.failedRotors(), 0u);
  EXPECT_TRUE(a.tableComplete());
}

// After a failure the table is rebuilt one cell (one LP) per step(), with no lateral thrust allowed
// until it is complete; it then equals the table computed in one go for the remaining rotors.
TEST(ActuatorEffectivenessRotors, TableRebuildIsIncrementalAndConservative) {
  const ParameterStore store = airframe("omni_octo.params");
  ActuatorEffectivenessRotors a;
  ASSERT_TRUE(a.load(store));
  ASSERT_TRUE(a.lateralLimit().isTable());
  const float intact = a.lateralLimit().maxLateral(0.3f, 0.4f);
  EXPECT_GT(intact, 0.05f);
  ASSERT_TRUE(a.setFailedRotors(1u << 5));
  ASSERT_TRUE(a.effectiveness().fullyActuated());
  EXPECT_FALSE(a.tableComplete());
  int steps = 0;
  while (!a.step()) {
    ++steps;
    ASSERT_LE(steps, LateralLimitBuilder::kCells);
    EXPECT_EQ(a.lateralLimit().maxLateral(0.3f, 0.4f), 0.f);
    EXPECT_EQ(a.lateralLimit().minOverDirections(0.4f), 0.f);
  }
  EXPECT_EQ(steps + 1, LateralLimitBuilder::kCells);  // exactly one cell per step
  EXPECT_TRUE(a.tableComplete());
  ASSERT_TRUE(a.lateralLimit().isTable());
  LateralThrustLimit direct;
  ASSERT_TRUE(computeLateralThrustLimit(a.effectiveness(), direct));
  for (int i = 0; i < LateralThrustLimit::kDirections; ++i) {
    for (int j = 0; j < LateralThrustLimit::kNormalLevels; ++j) {
      // (one 16-bit step of each table apart at most, 7.6e-6 for this airframe)
      EXPECT_NEAR(a.lateralLimit().entry(i, j), direct.entry(i, j), 1e-5f);
    }
  }
  EXPECT_LT(a.lateralLimit().maxLateral(0.3f, 0.4f), intact + 1e-6f);
}

// A constant FA_LAT_MAX stays in force through a rebuild; the table is there when it is dropped.
TEST(ActuatorEffectivenessRotors, ConstantLimitOverridesTheTable) {
  const ParameterStore store = airframe("omni_octo.params");
  ActuatorEffectivenessRotors a;
  ASSERT_TRUE(a.load(store));
  ASSERT_TRUE(a.setConstantLimit(0.12f));
  EXPECT_FALSE(a.lateralLimit().isTable());
  ASSERT_TRUE(a.loadIncremental(store));
  EXPECT_FLOAT_EQ(a.lateralLimit().maxLateral(1.f, 0.5f), 0.12f);
  while (!a.step()) {
    EXPECT_FLOAT_EQ(a.lateralLimit().maxLateral(1.f, 0.5f), 0.12f);
  }
  EXPECT_FLOAT_EQ(a.lateralLimit().maxLateral(1.f, 0.5f), 0.12f);
  ASSERT_TRUE(a.setConstantLimit(-1.f));
  EXPECT_TRUE(a.lateralLimit().isTable());
  EXPECT_FALSE(a.setConstantLimit(std::nanf("")));
}
