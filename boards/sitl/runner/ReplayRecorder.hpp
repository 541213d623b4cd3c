// fullact_sitl --record FILE: the flight's controller inputs in the replay format (boards/replay):
// every parameter at start, the launch, parameter changes, setpoints and landing as they happen,
// and the time and measured state of every update. The firmware image and the host replay the file
// through the same library and compare their rotor commands (docs/performance.md, "Firmware").
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include "Replay.hpp"
#include "fullact/flight_controller/FlightController.hpp"

namespace fullact::sitl {

class ReplayRecorder {
 public:
  // Opens `path` and writes the header and every parameter of `store`, then the init record.
  [[nodiscard]] bool open(const std::string& path, const ParameterStore& store, std::string& why);
  bool isOpen() const { return out_.is_open(); }

  void launch(bool in_air, const VehicleState& state);
  // The parameters of `store` that changed since the last call (or open()).
  void parametersChanged(const ParameterStore& store);
  void setpoint(const TrajectorySetpoint& sp) { ok_ = ok_ && writer_.setpoint(sp); }
  void land() { ok_ = ok_ && writer_.command(replay::Kind::Land); }
  void failedRotors(uint32_t mask) { ok_ = ok_ && writer_.failedRotors(mask); }
  void update(uint64_t time_us, const VehicleState& state) {
    ok_ = ok_ && writer_.update(time_us, state);
  }
  // Writes the end record and closes; false with `why` if any write failed.
  [[nodiscard]] bool close(std::string& why);

 private:
  class Sink final : public replay::ByteSink {
   public:
    explicit Sink(std::ofstream& out) : out_(out) {}
    bool write(const void* data, size_t n) override {
      out_.write(static_cast<const char*>(data), static_cast<std::streamsize>(n));
      return static_cast<bool>(out_);
    }

   private:
    std::ofstream& out_;
  };
  std::ofstream out_;
  Sink sink_{out_};
  replay::Writer writer_{sink_};
  std::vector<uint32_t> generations_;
  std::string path_;
  bool ok_{true};
};

}  // namespace fullact::sitl
