// The rotor airframe as the control allocation sees it (PX4: ActuatorEffectivenessRotors, which
// turns the CA_ROTORn_* parameters into the effectiveness matrix): the geometry, its effectiveness,
// and the attainable lateral thrust table the setpoint generators respect (docs/allocation.md).
#pragma once

#include <cstdint>

#include "fullact/control_allocation/Effectiveness.hpp"
#include "fullact/lateral_limit/LateralThrustLimit.hpp"
#include "fullact/parameters/Parameters.hpp"

namespace fullact {

class ActuatorEffectivenessRotors {
 public:
  // Reads and validates the geometry, builds the effectiveness and the lateral thrust table (a few
  // thousand small LPs: start-up work). Refused: everything unchanged.
  Result load(const ParameterStore& store);

  // True when a geometry parameter (CA_ROTOR*, CA_R_REV) changed since the last load().
  bool geometryChanged(const ParameterStore& store) const;
  // Whether `id` is one of those geometry parameters (applied by load() only, so never in flight).
  static bool isGeometryParameter(ParamId id);

  const Effectiveness& effectiveness() const { return effectiveness_; }
  // The attainable lateral thrust of the geometry (all zero for an underactuated one).
  const LateralThrustLimit& lateralLimit() const { return lateral_limit_; }

 private:
  static uint32_t geometryGeneration(const ParameterStore& store);

  Effectiveness effectiveness_{};
  LateralThrustLimit lateral_limit_{};
  uint32_t generation_{0};
};

}  // namespace fullact
