#include "fullact/control_allocation/AirframeGeometry.hpp"

namespace fullact {

namespace {

bool finite3(const Vec3& v) { return isFinite(v); }

// Writes "CA_ROTOR<n>_<suffix>" into buf (n < 100), without any formatting library.
void rotorParamName(char* buf, int n, const char* suffix) {
  const char prefix[] = "CA_ROTOR";
  int k = 0;
  for (const char* p = prefix; *p != '\0'; ++p) {
    buf[k++] = *p;
  }
  if (n >= 10) {
    buf[k++] = static_cast<char>('0' + n / 10);
  }
  buf[k++] = static_cast<char>('0' + n % 10);
  buf[k++] = '_';
  for (const char* p = suffix; *p != '\0'; ++p) {
    buf[k++] = *p;
  }
  buf[k] = '\0';
}

}  // namespace

Result validateGeometry(const AirframeGeometry& g) {
  if (g.count < 1 || g.count > kMaxRotors) {
    return Result::failure("rotor count out of range [1, 12]");
  }
  for (int i = 0; i < g.count; ++i) {
    const RotorGeometry& r = g.rotors[i];
    if (!finite3(r.position) || !finite3(r.axis) || !isFinite(r.ct) || !isFinite(r.km) ||
        !isFinite(r.u_min)) {
      return Result::failure("rotor geometry has a NaN or infinite value");
    }
    if (r.axis.norm() < 1e-6f) {
      return Result::failure("rotor axis is zero");
    }
    if (!(r.ct > 0.f)) {
      return Result::failure("rotor thrust coefficient CT must be > 0");
    }
    if (r.u_min < 0.f || r.u_min >= 1.f) {
      return Result::failure("rotor minimum command must be in [0, 1)");
    }
    for (int j = 0; j < i; ++j) {
      const RotorGeometry& o = g.rotors[j];
      // Two rotors at one point with one axis are the same rotor entered twice; coaxial pairs
      // (same position, opposite axis) are legitimate.
      if ((o.position - r.position).norm() < 1e-4f &&
          (o.axis.normalized() - r.axis.normalized()).norm() < 1e-4f) {
        return Result::failure("duplicate rotor: same position and axis as an earlier rotor");
      }
    }
  }
  return Result::success();
}

Result geometryFromParameters(ParameterLookup get, void* ctx, AirframeGeometry& out) {
  if (get == nullptr) {
    return Result::failure("no parameter lookup");
  }
  float count_f = 0.f;
  if (!get(ctx, "CA_ROTOR_COUNT", &count_f)) {
    return Result::failure("parameter CA_ROTOR_COUNT missing");
  }
  if (!isFinite(count_f) || count_f < 1.f || count_f > static_cast<float>(kMaxRotors)) {
    return Result::failure("rotor count out of range [1, 12]");
  }
  float rev_f = 0.f;
  if (!get(ctx, "CA_R_REV", &rev_f)) {
    rev_f = 0.f;
  }
  if (!isFinite(rev_f) || rev_f < 0.f || rev_f > 65535.f) {
    return Result::failure("CA_R_REV out of range");
  }
  const auto rev = static_cast<uint32_t>(rev_f);

  AirframeGeometry g;
  g.count = static_cast<int>(count_f);
  char name[24];
  for (int i = 0; i < g.count; ++i) {
    RotorGeometry& r = g.rotors[i];
    struct Field {
      const char* suffix;
      float* dst;
      bool required;
    };
    const Field fields[] = {
        {"PX", &r.position.x(), true}, {"PY", &r.position.y(), true}, {"PZ", &r.position.z(), true},
        {"AX", &r.axis.x(), true},     {"AY", &r.axis.y(), true},     {"AZ", &r.axis.z(), true},
        {"CT", &r.ct, true},           {"KM", &r.km, true},           {"MIN", &r.u_min, false}};
    for (const Field& f : fields) {
      rotorParamName(name, i, f.suffix);
      if (!get(ctx, name, f.dst) && f.required) {
        return Result::failure("a CA_ROTORn_* parameter of a configured rotor is missing");
      }
    }
    r.bidirectional = ((rev >> i) & 1u) != 0u;
  }
  const Result v = validateGeometry(g);
  if (!v) {
    return v;
  }
  out = g;
  return Result::success();
}

}  // namespace fullact
