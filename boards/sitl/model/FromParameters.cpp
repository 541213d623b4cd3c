#include "fullact_sim/FromParameters.hpp"

#include <cmath>

namespace fullact::sim {

namespace {

struct Reader {
  ParamGetter get;
  void* ctx;
  std::string missing;

  double operator()(const std::string& name) {
    float v = 0.f;
    if (!get(ctx, name.c_str(), &v)) {
      if (missing.empty()) {
        missing = name;
      }
      return 0.0;
    }
    return static_cast<double>(v);
  }
};

}  // namespace

bool vehicleFromParameters(ParamGetter get, void* ctx, VehicleDesc& out, std::string& why) {
  if (get == nullptr) {
    why = "no parameter lookup given";
    return false;
  }
  Reader read{get, ctx, ""};
  const double count_f = read("CA_ROTOR_COUNT");
  const double rev_f = read("CA_R_REV");
  if (!read.missing.empty()) {
    why = "parameter " + read.missing + " missing";
    return false;
  }
  if (!(count_f >= 1.0 && count_f <= kMaxRotors) || count_f != std::floor(count_f)) {
    why = "CA_ROTOR_COUNT must be an integer in 1.." + std::to_string(kMaxRotors);
    return false;
  }
  if (!(rev_f >= 0.0 && rev_f < 4096.0) || rev_f != std::floor(rev_f)) {
    why = "CA_R_REV must be an integer bitmask of 12 bits";
    return false;
  }
  const int count = static_cast<int>(count_f);
  const unsigned rev = static_cast<unsigned>(rev_f);

  VehicleDesc v;
  v.mass = read("SIH_MASS");
  const double ixx = read("SIH_IXX");
  const double iyy = read("SIH_IYY");
  const double izz = read("SIH_IZZ");
  const double ixy = read("SIH_IXY");
  const double ixz = read("SIH_IXZ");
  const double iyz = read("SIH_IYZ");
  v.inertia << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
  const double tau_up = read("SIH_T_TAU_UP");
  const double tau_down = read("SIH_T_TAU_DN");
  const double w_max = read("SIH_W_MAX");
  v.drag_linear = read("SIH_KDV");
  v.drag_angular = read("SIH_KDW");
  v.contact_point = Vec3d(read("SIH_ROD_X"), read("SIH_ROD_Y"), read("SIH_ROD_Z"));
  if (!(w_max > 0.0)) {
    why = "SIH_W_MAX must be positive";
    return false;
  }
  for (int i = 0; i < count; ++i) {
    const std::string p = "CA_ROTOR" + std::to_string(i) + "_";
    RotorDesc r;
    r.position = Vec3d(read(p + "PX"), read(p + "PY"), read(p + "PZ"));
    const Vec3d axis(read(p + "AX"), read(p + "AY"), read(p + "AZ"));
    const double ct = read(p + "CT");
    r.km = read(p + "KM");
    const double u_min = read(p + "MIN");
    if (!read.missing.empty()) {
      break;
    }
    if (!axis.allFinite() || axis.norm() < 1e-9) {
      why = p + "AX/AY/AZ must be a non-zero axis";
      return false;
    }
    if (!(u_min >= 0.0 && u_min < 1.0)) {
      why = p + "MIN must lie in [0, 1)";
      return false;
    }
    r.axis = axis.normalized();
    r.w_max = w_max;
    r.kf = ct / (w_max * w_max);
    r.bidirectional = ((rev >> i) & 1u) != 0u;
    r.w_min = r.bidirectional ? 0.0 : w_max * std::sqrt(u_min);
    r.tau_up = tau_up;
    r.tau_down = tau_down;
    v.rotors.push_back(r);
  }
  if (!read.missing.empty()) {
    why = "parameter " + read.missing + " missing";
    return false;
  }
  if (!checkVehicle(v, why)) {
    return false;
  }
  out = v;
  return true;
}

}  // namespace fullact::sim
