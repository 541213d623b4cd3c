// Flight replay: the inputs a FlightController received during a flight (parameters, commands,
// setpoints, rotor failures, and the time and state of every update), recorded compactly by the
// SITL (fullact_sitl --record) and played back open loop through the same library on any target:
// the firmware image under QEMU and the host both replay one file and their rotor commands are
// compared (docs/performance.md, "Firmware"). Pure code over byte streams: no heap, no I/O, no
// exceptions, so it builds for the host and for the Cortex-M4F alike.
//
// File: "FAREPLAY", u32 version, then records, each a kind byte and its payload (little endian):
//   'P' parameter  u8 name length, name, f32 value (by name: the SITL's table has board parameters
//                  the firmware lacks, which the player skips)
//   'I' init   'A' arm   'T' takeoff   'L' land   'D' disarm
//   'S' start in air, with the state (13 f32: position, velocity, attitude w x y z, body rates)
//   'W' setpoint    15 f32: position, velocity, acceleration, yaw, yawspeed, attitude w x y z
//   'F' failed rotors  u32 mask
//   'U' update   u32 microseconds since the previous update (the first: since 0), the state
//   'E' end
// Output of a replay: per update, u8 rotor count, that many f32 commands, u32 flags.
#pragma once

#include <cstddef>
#include <cstdint>

#include "fullact/flight_controller/FlightController.hpp"

namespace fullact::replay {

constexpr char kMagic[8] = {'F', 'A', 'R', 'E', 'P', 'L', 'A', 'Y'};
constexpr uint32_t kVersion = 1;

enum class Kind : uint8_t {
  Parameter = 'P',
  Init = 'I',
  Arm = 'A',
  Takeoff = 'T',
  Land = 'L',
  Disarm = 'D',
  StartInAir = 'S',
  Setpoint = 'W',
  FailedRotors = 'F',
  Update = 'U',
  End = 'E',
};

struct Record {
  Kind kind{Kind::End};
  char name[kParamNameMaxLen + 1]{};
  float value{0.f};
  uint32_t mask{0};
  uint64_t time_us{0};
  VehicleState state{};
  TrajectorySetpoint setpoint{};
};

class ByteSource {
 public:
  virtual bool read(void* data, size_t n) = 0;  // all n bytes, or false
 protected:
  ~ByteSource() = default;
};
class ByteSink {
 public:
  virtual bool write(const void* data, size_t n) = 0;

 protected:
  ~ByteSink() = default;
};

// ---- writing (the recorder) ------------------------------------------------------------------
class Writer {
 public:
  explicit Writer(ByteSink& sink) : sink_(sink) {}
  bool header();
  bool parameter(const char* name, float value);
  bool command(Kind kind);  // Init, Arm, Takeoff, Land, Disarm, End
  bool startInAir(const VehicleState& s);
  bool setpoint(const TrajectorySetpoint& sp);
  bool failedRotors(uint32_t mask);
  bool update(uint64_t time_us, const VehicleState& s);

 private:
  bool put(const void* data, size_t n) { return sink_.write(data, n); }
  bool putKind(Kind k);
  bool putState(const VehicleState& s);
  ByteSink& sink_;
  uint64_t last_us_{0};
};

// ---- reading and playing -----------------------------------------------------------------------
class Reader {
 public:
  explicit Reader(ByteSource& source) : source_(source) {}
  bool header();  // false: not a replay file of this version
  // The next record; false on a read error or an unknown kind (`why` says which).
  bool next(Record& r, const char** why);

 private:
  bool getState(VehicleState& s);
  ByteSource& source_;
  uint64_t last_us_{0};
};

// Applies a non-update record to the store and the controller (a parameter the table does not have
// is skipped; `forced`, if not null, is a parameter kept at its value whatever the file sets).
// false with `why` when the controller refuses (a refused parameter push is not an error: the
// controller's flags report it, as in flight).
struct Forced {
  ParamId id;
  float value;
};
bool apply(const Record& r, ParameterStore& store, FlightController& fc, const Forced* forced,
           const char** why);

// One output record of an update.
bool writeOutput(ByteSink& sink, const FlightControllerOutput& out);

}  // namespace fullact::replay
