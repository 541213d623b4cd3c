#include "fullact/parameters/Parameters.hpp"

#include <cstring>
#include <limits>

namespace fullact {

bool findParam(const char* name, ParamId* id) {
  if (name == nullptr) {
    return false;
  }
  // Linear scan: only used off the control loop (ground station, files), and the table is small.
  for (size_t i = 0; i < kParamCount; ++i) {
    if (std::strcmp(kParamMeta[i].name, name) == 0) {
      if (id != nullptr) {
        *id = static_cast<ParamId>(i);
      }
      return true;
    }
  }
  return false;
}

Result validateParam(ParamId id, float value) {
  if (paramIndex(id) >= kParamCount) {
    return Result::failure("unknown parameter id");
  }
  const ParamMeta& m = paramMeta(id);
  if (!std::isfinite(value)) {
    return Result::failure("value is not finite");
  }
  if (m.type == ParamType::INT32 && value != std::trunc(value)) {
    return Result::failure("INT32 parameter needs an integral value");
  }
  if (value < m.min) {
    return Result::failure("value below minimum");
  }
  if (value > m.max) {
    return Result::failure("value above maximum");
  }
  return Result::success();
}

void ParameterStore::resetToDefaults() {
  for (size_t i = 0; i < kParamCount; ++i) {
    Value v;
    if (kParamMeta[i].type == ParamType::INT32) {
      v.i = static_cast<int32_t>(kParamMeta[i].default_value);
    } else {
      v.f = kParamMeta[i].default_value;
    }
    store(i, v);
  }
}

void ParameterStore::store(size_t index, Value v) {
  const bool is_int = kParamMeta[index].type == ParamType::INT32;
  const bool same = is_int ? (values_[index].i == v.i) : (values_[index].f == v.f);
  // The first store (generation 0) always counts, so a fresh store reports every value once.
  if (same && param_generation_[index] != 0) {
    return;
  }
  values_[index] = v;
  ++param_generation_[index];
  ++generation_;
}

float ParameterStore::getFloat(ParamId id) const {
  const size_t i = paramIndex(id);
  return kParamMeta[i].type == ParamType::INT32 ? static_cast<float>(values_[i].i) : values_[i].f;
}

int32_t ParameterStore::getInt(ParamId id) const {
  const size_t i = paramIndex(id);
  return kParamMeta[i].type == ParamType::INT32 ? values_[i].i : static_cast<int32_t>(values_[i].f);
}

Result ParameterStore::setFloat(ParamId id, float value) {
  if (paramIndex(id) >= kParamCount) {
    return Result::failure("unknown parameter id");
  }
  if (paramMeta(id).type != ParamType::FLOAT) {
    return Result::failure("parameter is INT32, not FLOAT");
  }
  return set(id, value);
}

Result ParameterStore::setInt(ParamId id, int32_t value) {
  if (paramIndex(id) >= kParamCount) {
    return Result::failure("unknown parameter id");
  }
  if (paramMeta(id).type != ParamType::INT32) {
    return Result::failure("parameter is FLOAT, not INT32");
  }
  return set(id, static_cast<float>(value));
}

Result ParameterStore::set(ParamId id, float value) {
  const Result r = validateParam(id, value);
  if (!r) {
    return r;
  }
  const size_t i = paramIndex(id);
  Value v;
  if (kParamMeta[i].type == ParamType::INT32) {
    v.i = static_cast<int32_t>(value);
  } else {
    v.f = value;
  }
  store(i, v);
  return Result::success();
}

Result ParameterStore::setByName(const char* name, float value) {
  ParamId id;
  if (!findParam(name, &id)) {
    return Result::failure("unknown parameter name");
  }
  return set(id, value);
}

bool ParameterStore::getByName(const char* name, float* out) const {
  ParamId id;
  if (!findParam(name, &id)) {
    return false;
  }
  if (out != nullptr) {
    *out = getFloat(id);
  }
  return true;
}

bool ParameterStore::isDefault(ParamId id) const {
  return getFloat(id) == paramMeta(id).default_value;
}

bool ParameterStore::lookup(void* ctx, const char* name, float* out) {
  if (ctx == nullptr) {
    return false;
  }
  return static_cast<const ParameterStore*>(ctx)->getByName(name, out);
}

// ---- .params text ------------------------------------------------------------------------------

namespace {

bool isSpace(char c) { return c == ' ' || c == '\t'; }

// One field of a line: [begin, end) into the text.
struct Field {
  const char* begin{nullptr};
  size_t len{0};
};

// Copies a field into a NUL-terminated buffer; fails if it does not fit.
bool copyField(const Field& f, char* out, size_t cap) {
  if (f.len + 1 > cap) {
    return false;
  }
  std::memcpy(out, f.begin, f.len);
  out[f.len] = '\0';
  return true;
}

// Numbers are parsed here rather than by strtol / strtof: the C library's strtof may take heap
// memory for a value with many digits (newlib's does), and the firmware has no heap.
bool parseLong(const Field& f, long lo, long hi, long* out) {
  const char* p = f.begin;
  const char* const end = f.begin + f.len;
  const bool neg = p < end && *p == '-';
  if (p < end && (*p == '-' || *p == '+')) {
    ++p;
  }
  if (p == end) {
    return false;
  }
  long v = 0;
  for (; p < end; ++p) {
    if (*p < '0' || *p > '9' || v > 100000000L) {  // (no valid field is that long)
      return false;
    }
    v = v * 10 + (*p - '0');
  }
  v = neg ? -v : v;
  if (v < lo || v > hi) {
    return false;
  }
  *out = v;
  return true;
}

bool matchWord(const char* p, const char* end, const char* word) {
  for (; *word != '\0'; ++p, ++word) {
    if (p == end || (*p | 0x20) != *word) {
      return false;
    }
  }
  return p == end;
}

// Decimal floating point (optional sign, digits with an optional point, optional exponent), or
// inf / infinity / nan. The first 19 significant digits are kept exactly; m * 10^e is then formed
// in double, exactly when m < 2^53 and |e| <= 22 (so the float is correctly rounded), within a few
// double ulps otherwise.
bool parseFloat(const Field& f, float* out) {
  const char* p = f.begin;
  const char* const end = f.begin + f.len;
  const bool neg = p < end && *p == '-';
  if (p < end && (*p == '-' || *p == '+')) {
    ++p;
  }
  if (matchWord(p, end, "inf") || matchWord(p, end, "infinity")) {
    *out = neg ? -std::numeric_limits<float>::infinity() : std::numeric_limits<float>::infinity();
    return true;
  }
  if (matchWord(p, end, "nan")) {
    *out = std::numeric_limits<float>::quiet_NaN();
    return true;
  }
  uint64_t m = 0;
  int digits = 0;  // significant digits kept in m
  int exp10 = 0;
  bool any = false;
  bool point = false;
  for (; p < end; ++p) {
    if (*p == '.' && !point) {
      point = true;
      continue;
    }
    if (*p < '0' || *p > '9') {
      break;
    }
    any = true;
    if (m == 0 && *p == '0') {
      exp10 -= point ? 1 : 0;  // leading zeros
      continue;
    }
    if (digits < 19) {
      m = m * 10 + static_cast<uint64_t>(*p - '0');
      ++digits;
      exp10 -= point ? 1 : 0;
    } else {
      exp10 += point ? 0 : 1;  // digits past the 19th only scale
    }
  }
  if (!any) {
    return false;
  }
  if (p < end && (*p == 'e' || *p == 'E')) {
    ++p;
    const bool eneg = p < end && *p == '-';
    if (p < end && (*p == '-' || *p == '+')) {
      ++p;
    }
    if (p == end) {
      return false;
    }
    int e = 0;
    for (; p < end; ++p) {
      if (*p < '0' || *p > '9') {
        return false;
      }
      e = e < 10000 ? e * 10 + (*p - '0') : e;
    }
    exp10 += eneg ? -e : e;
  }
  if (p != end) {
    return false;
  }
  static constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                      1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                      1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  double v = static_cast<double>(m);
  if (m != 0) {
    // Beyond float's range either way: no need to scale further.
    exp10 = exp10 > 60 ? 60 : (exp10 < -80 ? -80 : exp10);
    while (exp10 > 22) {
      v *= 1e22;
      exp10 -= 22;
    }
    while (exp10 < -22) {
      v /= 1e22;
      exp10 += 22;
    }
    v = exp10 >= 0 ? v * kPow10[exp10] : v / kPow10[-exp10];
  }
  const auto fv = static_cast<float>(v);  // (out of float's range: infinity, refused later)
  *out = neg ? -fv : fv;
  return true;
}

// A parsed, validated line.
struct ParsedLine {
  bool has_param{false};  // false: comment, blank or skipped unknown name
  bool has_ids{false};    // a parameter line (even one skipped as unknown): the ids below are set
  long vehicle{0};
  long component{0};
  ParamId id{};
  float value{0.f};
};

Result failLine(ParamLoadError* err, uint32_t line, const char* why) {
  if (err != nullptr) {
    err->line = line;
    err->message = why;
  }
  return Result::failure(why);
}

Result parseLine(const char* begin, const char* end, uint32_t line_no,
                 const ParamLoadOptions& options, ParamLoadError* err, ParsedLine* out) {
  out->has_param = false;
  out->has_ids = false;
  if (err != nullptr) {
    err->name[0] = '\0';  // a problem on this line names this line's parameter or none
  }
  while (begin < end && (isSpace(*begin) || *begin == '\r')) {
    ++begin;
  }
  while (end > begin && (isSpace(end[-1]) || end[-1] == '\r')) {
    --end;
  }
  if (begin == end || *begin == '#') {
    return Result::success();
  }
  Field fields[5];
  int n = 0;
  const char* p = begin;
  while (p < end) {
    while (p < end && isSpace(*p)) {
      ++p;
    }
    if (p == end) {
      break;
    }
    const char* s = p;
    while (p < end && !isSpace(*p)) {
      ++p;
    }
    if (n == 5) {
      return failLine(err, line_no, "too many fields (expected 5)");
    }
    fields[n].begin = s;
    fields[n].len = static_cast<size_t>(p - s);
    ++n;
  }
  if (n != 5) {
    return failLine(err, line_no,
                    "too few fields (expected vehicle, component, name, value, type)");
  }
  long vehicle = 0;
  long component = 0;
  long type = 0;
  if (!parseLong(fields[0], 0, 255, &vehicle)) {
    return failLine(err, line_no, "bad vehicle id");
  }
  if (!parseLong(fields[1], 0, 255, &component)) {
    return failLine(err, line_no, "bad component id");
  }
  char name[kParamNameMaxLen + 1];
  if (!copyField(fields[2], name, sizeof(name))) {
    return failLine(err, line_no, "parameter name longer than 16 characters");
  }
  if (err != nullptr) {
    std::memcpy(err->name, name, sizeof(name));
  }
  if (!parseLong(fields[4], 0, 255, &type)) {
    return failLine(err, line_no, "bad type field");
  }
  if (type != kMavParamTypeInt32 && type != kMavParamTypeReal32) {
    return failLine(err, line_no, "unsupported MAV_PARAM_TYPE (expected 6 = INT32 or 9 = REAL32)");
  }
  out->has_ids = true;
  out->vehicle = vehicle;
  out->component = component;
  ParamId id;
  if (!findParam(name, &id)) {
    if (options.ignore_unknown) {
      return Result::success();
    }
    return failLine(err, line_no, "unknown parameter name");
  }
  const ParamMeta& m = paramMeta(id);
  const bool is_int = m.type == ParamType::INT32;
  if (is_int != (type == kMavParamTypeInt32)) {
    return failLine(err, line_no, "type does not match the parameter's type");
  }
  float value = 0.f;
  if (is_int) {
    long iv = 0;
    if (!parseLong(fields[3], -16777216L, 16777216L, &iv)) {
      return failLine(err, line_no, "bad INT32 value");
    }
    value = static_cast<float>(iv);
  } else if (!parseFloat(fields[3], &value)) {
    return failLine(err, line_no, "bad REAL32 value");
  }
  const Result r = validateParam(id, value);
  if (!r) {
    return failLine(err, line_no, r.message);
  }
  out->has_param = true;
  out->id = id;
  out->value = value;
  return Result::success();
}

// Calls fn(begin, end, line_no) for each line; stops at the first failure.
template <typename Fn>
Result forEachLine(const char* text, size_t len, Fn&& fn) {
  const char* p = text;
  const char* const stop = text + len;
  uint32_t line_no = 0;
  while (p < stop) {
    ++line_no;
    const char* e = static_cast<const char*>(std::memchr(p, '\n', static_cast<size_t>(stop - p)));
    if (e == nullptr) {
      e = stop;
    }
    const Result r = fn(p, e, line_no);
    if (!r) {
      return r;
    }
    p = (e < stop) ? e + 1 : stop;
  }
  return Result::success();
}

}  // namespace

Result loadParamsText(ParameterStore& store, const char* text, size_t len, ParamLoadError* err,
                      const ParamLoadOptions& options, size_t* applied) {
  if (err != nullptr) {
    *err = ParamLoadError{};
  }
  if (applied != nullptr) {
    *applied = 0;
  }
  if (text == nullptr && len > 0) {
    return failLine(err, 0, "no text");
  }
  if (text != nullptr && std::memchr(text, '\0', len) != nullptr) {
    return failLine(err, 0, "text contains a NUL byte");
  }
  // A UTF-8 byte order mark (editors on Windows write one) is not part of the first line.
  if (len >= 3 && std::memcmp(text, "\xEF\xBB\xBF", 3) == 0) {
    text += 3;
    len -= 3;
  }
  // Pass 1: validate every line, remember which parameters appear (duplicates are errors).
  // One file holds one component's parameters: ids that differ between lines are refused.
  bool seen[kParamCount] = {};
  bool have_ids = false;
  long vehicle = 0;
  long component = 0;
  Result r = forEachLine(text, len, [&](const char* b, const char* e, uint32_t line_no) {
    ParsedLine pl;
    const Result lr = parseLine(b, e, line_no, options, err, &pl);
    if (!lr) {
      return lr;
    }
    if (pl.has_ids) {
      if (!have_ids) {
        have_ids = true;
        vehicle = pl.vehicle;
        component = pl.component;
      } else if (pl.vehicle != vehicle) {
        return failLine(err, line_no, "vehicle id differs from the first parameter line's");
      } else if (pl.component != component) {
        return failLine(err, line_no, "component id differs from the first parameter line's");
      }
    }
    if (pl.has_param) {
      const size_t i = paramIndex(pl.id);
      if (seen[i]) {
        return failLine(err, line_no, "parameter appears twice");
      }
      seen[i] = true;
    }
    return Result::success();
  });
  if (!r) {
    return r;
  }
  // Pass 2: everything is known valid, apply. Cannot fail.
  size_t count = 0;
  r = forEachLine(text, len, [&](const char* b, const char* e, uint32_t line_no) {
    ParsedLine pl;
    const Result lr = parseLine(b, e, line_no, options, nullptr, &pl);
    if (lr && pl.has_param) {
      (void)store.set(pl.id, pl.value);  // validated in pass 1
      ++count;
    }
    return lr;
  });
  if (err != nullptr) {
    err->name[0] = '\0';
  }
  if (applied != nullptr) {
    *applied = count;
  }
  return r;
}

}  // namespace fullact
