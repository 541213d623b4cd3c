// Where the CA_* parameters flow into the control allocation (PX4: control_allocator's
// parameters_updated and ActuatorEffectivenessRotors).
#include "fullact/control_allocation/ControlAllocator.hpp"

namespace fullact {

static_assert(paramMeta(ParamId::CA_ROTOR_COUNT).max == static_cast<float>(kMaxRotors),
              "CA_ROTOR_COUNT's maximum must be kMaxRotors");

void readParams(const ParameterStore& store, ControlAllocatorParams& out) {
  out.method = static_cast<AllocationMethod>(store.getInt(ParamId::CA_METHOD));
  out.priority = static_cast<AllocationPriority>(store.getInt(ParamId::CA_PRIO));
}

Result readGeometry(const ParameterStore& store, AirframeGeometry& out) {
  // The store is only read: lookup takes a void* context for C-style callers.
  return geometryFromParameters(&ParameterStore::lookup,
                                const_cast<void*>(static_cast<const void*>(&store)), out);
}

Result configure(ControlAllocator& module, const ParameterStore& store) {
  ControlAllocatorParams p;
  readParams(store, p);
  return module.setParams(p);
}

}  // namespace fullact
