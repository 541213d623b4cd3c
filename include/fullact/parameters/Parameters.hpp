// The parameter system: one static table of every parameter (built from defs/*.def through
// ParamList.inc), an id per parameter, and a store of current values with validation.
//
// Columns of a definition row (PX4 parameter metadata):
//   FULLACT_PARAM(NAME, TYPE, DEFAULT, MIN, MAX, UNIT, GROUP, SHORT, LONG, ENUM)
//   NAME    identifier, at most 16 characters (MAVLink param_id, checked at compile time)
//   TYPE    INT32 or FLOAT
//   DEFAULT, MIN, MAX   numbers; DEFAULT must lie in [MIN, MAX] (checked at compile time)
//   UNIT, GROUP, SHORT, LONG   string literals (LONG may be "")
//   ENUM    "0:Name;1:Name" for enumerated INT32 parameters, else ""
//
// Modules never read the store in their inner loop: FlightController compares the store's
// generation counter with the one it saw last and, when it changed, pushes the new values into the
// modules' setters (the one place where parameters flow in). So a parameter set mid-flight takes
// effect at the next controller update.
#pragma once

#include <cstddef>
#include <cstdint>

#include "fullact/common/math.hpp"

namespace fullact {

// INT32 / FLOAT are the spellings of the .def files; Int32 / Float the same values in C++ style.
enum class ParamType : uint8_t { INT32 = 0, FLOAT = 1, Int32 = INT32, Float = FLOAT };

enum class ParamId : uint16_t {
#define FULLACT_PARAM(NAME, TYPE, DEFAULT, MIN, MAX, UNIT, GROUP, SHORT, LONG, ENUM) NAME,
#include "fullact/parameters/ParamList.inc"
#undef FULLACT_PARAM
};

constexpr size_t kParamNameMaxLen = 16;  // PX4 / MAVLink rule

struct ParamMeta {
  const char* name;
  ParamType type;
  float default_value;  // INT32 defaults are stored exactly (|v| < 2^24)
  float min;
  float max;
  const char* unit;
  const char* group;
  const char* short_desc;
  const char* long_desc;
  const char* enum_values;  // "0:Name;1:Name" or ""
};

inline constexpr ParamMeta kParamMeta[] = {
#define FULLACT_PARAM(NAME, TYPE, DEFAULT, MIN, MAX, UNIT, GROUP, SHORT, LONG, ENUM) \
  {#NAME,                                                                            \
   ParamType::TYPE,                                                                  \
   static_cast<float>(DEFAULT),                                                      \
   static_cast<float>(MIN),                                                          \
   static_cast<float>(MAX),                                                          \
   UNIT,                                                                             \
   GROUP,                                                                            \
   SHORT,                                                                            \
   LONG,                                                                             \
   ENUM},
#include "fullact/parameters/ParamList.inc"
#undef FULLACT_PARAM
};

constexpr size_t kParamCount = sizeof(kParamMeta) / sizeof(kParamMeta[0]);

namespace param_detail {
constexpr bool integral(float v) {
  return v == static_cast<float>(static_cast<int32_t>(v)) && v < 16777216.f && v > -16777216.f;
}
constexpr bool rowValid(ParamType type, float def, float lo, float hi) {
  return lo <= hi && def >= lo && def <= hi &&
         (type == ParamType::FLOAT || (integral(def) && integral(lo) && integral(hi)));
}
}  // namespace param_detail

// Compile-time checks of every row: a bad row names itself in the compiler error.
#define FULLACT_PARAM(NAME, TYPE, DEFAULT, MIN, MAX, UNIT, GROUP, SHORT, LONG, ENUM)             \
  static_assert(sizeof(#NAME) - 1 <= kParamNameMaxLen, "parameter name longer than 16: " #NAME); \
  static_assert(param_detail::rowValid(ParamType::TYPE, static_cast<float>(DEFAULT),             \
                                       static_cast<float>(MIN), static_cast<float>(MAX)),        \
                "parameter default outside [min, max] or non-integral INT32: " #NAME);
#include "fullact/parameters/ParamList.inc"
#undef FULLACT_PARAM

// Position of a parameter in kParamMeta and in the store's arrays (ids are dense from 0).
constexpr size_t paramIndex(ParamId id) { return static_cast<size_t>(id); }
constexpr const ParamMeta& paramMeta(ParamId id) { return kParamMeta[paramIndex(id)]; }

// Finds a parameter by its exact name. Returns false (and leaves *id alone) when there is none.
bool findParam(const char* name, ParamId* id);

// Checks a value against a parameter's type and bounds without setting it. INT32 values must be
// integral. NaN and infinity are always refused.
Result validateParam(ParamId id, float value);

class ParameterStore {
 public:
  ParameterStore() { resetToDefaults(); }

  // Every parameter back to its default; counts as a change of each one that differed.
  void resetToDefaults();

  float getFloat(ParamId id) const;  // FLOAT parameters; an INT32 one is returned converted
  int32_t getInt(ParamId id) const;  // INT32 parameters; a FLOAT one is returned truncated
  bool getBool(ParamId id) const { return getInt(id) != 0; }
  float get(ParamId id) const { return getFloat(id); }

  // Typed setters: refuse a value of the wrong type, out of range or not finite; the old value is
  // kept on refusal. Setting the value it already has is accepted and does not count as a change.
  Result setFloat(ParamId id, float value);
  Result setInt(ParamId id, int32_t value);
  // Generic setter as MAVLink carries values (float); INT32 parameters take integral values.
  Result set(ParamId id, float value);

  Result setByName(const char* name, float value);
  bool getByName(const char* name, float* out) const;

  bool isDefault(ParamId id) const;

  // Incremented on every accepted change of any parameter: a module compares it with the value it
  // saw at its last update. The per-parameter counter tells which values changed.
  uint32_t generation() const { return generation_; }
  uint32_t generation(ParamId id) const { return param_generation_[paramIndex(id)]; }

  // C callback for code that reads parameters by name (e.g. the allocation's geometry loader):
  // ctx must point at a ParameterStore. Returns false if the name is unknown.
  static bool lookup(void* ctx, const char* name, float* out);

 private:
  union Value {
    float f;
    int32_t i;
  };
  void store(size_t index, Value v);

  Value values_[kParamCount]{};
  uint32_t param_generation_[kParamCount]{};
  uint32_t generation_{0};
};

// ---- QGroundControl .params text (pure functions over a buffer: no I/O, no heap) ----------------
//
// Format: lines starting with '#' are comments; every other non-blank line is
//   vehicle_id <TAB> component_id <TAB> name <TAB> value <TAB> type
// with type the MAV_PARAM_TYPE: 6 = INT32, 9 = REAL32. Fields may be separated by tabs or spaces.
// Every parameter line must carry the same vehicle and component id (one file, one component); a
// UTF-8 byte order mark at the start is skipped.

constexpr int kMavParamTypeInt32 = 6;
constexpr int kMavParamTypeReal32 = 9;

struct ParamLoadError {
  uint32_t line{0};  // 1-based line of the problem, 0 when not about one line
  const char* message{""};
  char name[kParamNameMaxLen + 1]{};  // the parameter on that line, if it got that far
};

struct ParamLoadOptions {
  bool ignore_unknown{false};  // skip names this firmware does not have (e.g. a full PX4 dump)
};

// Validates every line first and applies all of them only if every line is valid (all or nothing).
// A parameter present twice is an error. On error *err (if given) names the line and the problem
// and the store is unchanged. *applied (if given) receives the number of parameters set.
Result loadParamsText(ParameterStore& store, const char* text, size_t len, ParamLoadError* err,
                      const ParamLoadOptions& options = ParamLoadOptions{},
                      size_t* applied = nullptr);

struct ParamWriteOptions {
  uint8_t vehicle_id{1};
  uint8_t component_id{1};
  bool only_changed{false};  // write only parameters that differ from their default
};

// Writes a QGC .params text into buf (always NUL-terminated when cap > 0). *needed receives the
// full length without the NUL; fails if cap is too small (buf then holds a truncated text).
Result writeParamsText(const ParameterStore& store, char* buf, size_t cap, size_t* needed,
                       const ParamWriteOptions& options = ParamWriteOptions{});

}  // namespace fullact
