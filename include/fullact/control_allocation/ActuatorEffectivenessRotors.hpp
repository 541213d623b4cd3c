// The rotor airframe as the control allocation sees it (PX4: ActuatorEffectivenessRotors, which
// turns the CA_ROTORn_* parameters into the effectiveness matrix): the geometry, its effectiveness
// with the rotors that failed taken out, and the lateral thrust limit the setpoint generators
// respect (docs/allocation.md).
//
// The limit in force is one object: the constant FA_LAT_MAX when that is >= 0, else the attainable
// lateral thrust table of the remaining rotors. The table is a few thousand small LPs. load() at
// start-up computes it in one go; every later change (a geometry loaded with loadIncremental(), a
// rotor failure) rebuilds it a cell per step(), which the flight controller calls once per update,
// so no call ever does more than one LP of it. While a rebuild is in progress the table's limit is
// 0 (no lateral thrust: conservative, whatever the new geometry can do).
#pragma once

#include <cstdint>

#include "fullact/control_allocation/AttainableThrust.hpp"
#include "fullact/control_allocation/Effectiveness.hpp"
#include "fullact/lateral_limit/LateralThrustLimit.hpp"
#include "fullact/parameters/Parameters.hpp"

namespace fullact {

class ActuatorEffectivenessRotors {
 public:
  // Reads and validates the geometry, builds the effectiveness and the lateral thrust table in one
  // go (start-up work). No rotor failed. Refused: everything unchanged.
  Result load(const ParameterStore& store);
  // The same, with the table rebuilt by step() (a change on the ground, after start-up).
  Result loadIncremental(const ParameterStore& store);

  // True when a geometry parameter (CA_ROTOR*, CA_R_REV) changed since the last load.
  bool geometryChanged(const ParameterStore& store) const;
  // Whether `id` is one of those geometry parameters (applied by load() only, so never in flight).
  static bool isGeometryParameter(ParamId id);

  // Rotor failures in flight (bit i: CA_ROTORi failed; see Effectiveness::setFailedRotors). The
  // effectiveness changes at once; the table is rebuilt by step(). Refused (a bit past the rotor
  // count, or no geometry): nothing changes. failed_min: see Effectiveness::setFailedRotors.
  Result setFailedRotors(uint32_t mask, float failed_min = 1.f);
  uint32_t failedRotors() const { return effectiveness_.failedRotors(); }

  // The lateral limit's source: lat_max >= 0 a constant (FA_LAT_MAX), < 0 the table.
  Result setConstantLimit(float lat_max);

  // One cell (one LP) of a table rebuild, if one is in progress; true when the table is complete.
  bool step();
  bool tableComplete() const { return builder_.done(); }

  const Effectiveness& effectiveness() const { return effectiveness_; }
  // The limit in force (all zero for an underactuated geometry).
  const LateralThrustLimit& lateralLimit() const { return lateral_limit_; }

 private:
  static uint32_t geometryGeneration(const ParameterStore& store);
  Result read(const ParameterStore& store);
  void startRebuild();
  void selectLimit();  // the constant, the finished table, or 0 during a rebuild

  Effectiveness effectiveness_{};
  LateralThrustLimit lateral_limit_{};
  LateralLimitBuilder builder_{};
  float lat_max_{-1.f};
  uint32_t generation_{0};
};

}  // namespace fullact
