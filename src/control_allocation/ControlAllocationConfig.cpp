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

namespace {

// The CA_ROTORn_* rows are consecutive, nine per rotor in the order below (ca.def's
// FULLACT_CA_ROTOR): the geometry is read by index, not by name (a name lookup per value made a
// geometry read cost about 100 k instructions on a Cortex-M4F).
enum RotorField : int { kPx, kPy, kPz, kAx, kAy, kAz, kCt, kKm, kMin, kRotorFields };
constexpr size_t rotorParam(int rotor, int field) {
  return paramIndex(ParamId::CA_ROTOR0_PX) + static_cast<size_t>(rotor * kRotorFields + field);
}
static_assert(rotorParam(0, kMin) == paramIndex(ParamId::CA_ROTOR0_MIN) &&
                  rotorParam(1, kPx) == paramIndex(ParamId::CA_ROTOR1_PX) &&
                  rotorParam(kMaxRotors - 1, kMin) == paramIndex(ParamId::CA_ROTOR11_MIN),
              "CA_ROTORn_* must be consecutive, nine per rotor");

}  // namespace

Result readGeometry(const ParameterStore& store, AirframeGeometry& out) {
  const int32_t count = store.getInt(ParamId::CA_ROTOR_COUNT);
  if (count < 1 || count > kMaxRotors) {
    return Result::failure("rotor count out of range [1, 12]");
  }
  const auto rev = static_cast<uint32_t>(store.getInt(ParamId::CA_R_REV));
  AirframeGeometry g;
  g.count = count;
  for (int i = 0; i < count; ++i) {
    auto get = [&](int field) {
      return store.getFloat(static_cast<ParamId>(rotorParam(i, field)));
    };
    RotorGeometry& r = g.rotors[i];
    r.position = Vec3(get(kPx), get(kPy), get(kPz));
    r.axis = Vec3(get(kAx), get(kAy), get(kAz));
    r.ct = get(kCt);
    r.km = get(kKm);
    r.u_min = get(kMin);
    r.bidirectional = ((rev >> i) & 1u) != 0u;
  }
  const Result v = validateGeometry(g);
  if (!v) {
    return v;
  }
  out = g;
  return Result::success();
}

Result configure(ControlAllocation& module, const ParameterStore& store) {
  ControlAllocatorParams p;
  readParams(store, p);
  return module.setParams(p);
}

}  // namespace fullact
