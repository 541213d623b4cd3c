#include "fullact/control_allocation/ActuatorEffectivenessRotors.hpp"

#include <cstring>

#include "fullact/control_allocation/AttainableThrust.hpp"
#include "fullact/control_allocation/ControlAllocator.hpp"

namespace fullact {

bool ActuatorEffectivenessRotors::isGeometryParameter(ParamId id) {
  const char* name = paramMeta(id).name;
  return std::strncmp(name, "CA_ROTOR", 8) == 0 || std::strcmp(name, "CA_R_REV") == 0;
}

uint32_t ActuatorEffectivenessRotors::geometryGeneration(const ParameterStore& store) {
  // The sum of the change counters of every geometry parameter changes whenever one of them does.
  uint32_t g = 0;
  for (size_t i = 0; i < kParamCount; ++i) {
    if (isGeometryParameter(static_cast<ParamId>(i))) {
      g += store.generation(static_cast<ParamId>(i));
    }
  }
  return g;
}

bool ActuatorEffectivenessRotors::geometryChanged(const ParameterStore& store) const {
  return geometryGeneration(store) != generation_;
}

Result ActuatorEffectivenessRotors::load(const ParameterStore& store) {
  AirframeGeometry geometry;
  Result r = readGeometry(store, geometry);
  Effectiveness eff;
  if (r) {
    r = eff.setGeometry(geometry);
  }
  if (!r) {
    return r;
  }
  effectiveness_ = eff;
  if (!computeLateralThrustLimit(effectiveness_, lateral_limit_)) {
    (void)lateral_limit_.setConstant(0.f);  // (0 is always accepted): no lateral capacity
  }
  generation_ = geometryGeneration(store);
  return Result::success();
}

}  // namespace fullact
