#include "fullact/control_allocation/ActuatorEffectivenessRotors.hpp"

#include "fullact/control_allocation/ControlAllocator.hpp"

namespace fullact {

bool ActuatorEffectivenessRotors::isGeometryParameter(ParamId id) {
  const char* name = paramMeta(id).name;
  return std::strncmp(name, "CA_ROTOR", 8) == 0 || std::strcmp(name, "CA_R_REV") == 0;
}

uint32_t ActuatorEffectivenessRotors::geometryGeneration(const ParameterStore& store) {
  // The sum of the change counters of every geometry parameter (CA_ROTOR_COUNT, CA_R_REV and the
  // consecutive CA_ROTORn_* rows) changes whenever one of them does.
  uint32_t g = store.generation(ParamId::CA_ROTOR_COUNT) + store.generation(ParamId::CA_R_REV);
  for (size_t i = paramIndex(ParamId::CA_ROTOR0_PX); i <= paramIndex(ParamId::CA_ROTOR11_MIN);
       ++i) {
    g += store.generation(static_cast<ParamId>(i));
  }
  return g;
}

bool ActuatorEffectivenessRotors::geometryChanged(const ParameterStore& store) const {
  return geometryGeneration(store) != generation_;
}

Result ActuatorEffectivenessRotors::read(const ParameterStore& store) {
  AirframeGeometry geometry;
  Result r = readGeometry(store, geometry);
  if (r) {
    r = effectiveness_.setGeometry(geometry);  // (refused: unchanged; no copy on the stack)
  }
  if (!r) {
    return r;
  }
  generation_ = geometryGeneration(store);
  return Result::success();
}

Result ActuatorEffectivenessRotors::load(const ParameterStore& store) {
  const Result r = read(store);
  if (r) {
    startRebuild();
    (void)builder_.step(effectiveness_, lateral_limit_, LateralLimitBuilder::kCells);
    selectLimit();
  }
  return r;
}

Result ActuatorEffectivenessRotors::loadIncremental(const ParameterStore& store) {
  const Result r = read(store);
  if (r) {
    startRebuild();
  }
  return r;
}

Result ActuatorEffectivenessRotors::setFailedRotors(uint32_t mask, float failed_min) {
  const uint32_t before = effectiveness_.failedRotors();
  const Effectiveness::RotorVector lo = effectiveness_.uMin();
  const Result r = effectiveness_.setFailedRotors(mask, failed_min);
  if (r && (mask != before || effectiveness_.uMin() != lo)) {
    startRebuild();
  }
  return r;
}

Result ActuatorEffectivenessRotors::setConstantLimit(float lat_max) {
  if (!std::isfinite(lat_max)) {
    return Result::failure("FA_LAT_MAX: lateral limit must be finite");
  }
  lat_max_ = lat_max;
  selectLimit();
  return Result::success();
}

void ActuatorEffectivenessRotors::startRebuild() {
  builder_.start();
  selectLimit();
}

bool ActuatorEffectivenessRotors::step() {
  if (builder_.done()) {
    return true;
  }
  if (builder_.step(effectiveness_, lateral_limit_, 1)) {
    selectLimit();
  }
  return builder_.done();
}

void ActuatorEffectivenessRotors::selectLimit() {
  if (lat_max_ >= 0.f) {
    (void)lateral_limit_.setConstant(lat_max_);  // (finite and >= 0: accepted)
  } else if (builder_.done()) {
    lateral_limit_.useTable();
  } else {
    (void)lateral_limit_.setConstant(0.f);
  }
}

}  // namespace fullact
