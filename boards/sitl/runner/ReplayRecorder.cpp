#include "ReplayRecorder.hpp"

#include <filesystem>
#include <system_error>

namespace fullact::sitl {

bool ReplayRecorder::open(const std::string& path, const ParameterStore& store, std::string& why) {
  path_ = path;
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) {
    std::filesystem::create_directories(parent, ec);  // (a failure shows as the open's)
  }
  out_.open(path, std::ios::binary | std::ios::trunc);
  if (!out_) {
    why = "record: cannot write " + path;
    return false;
  }
  ok_ = writer_.header();
  generations_.assign(kParamCount, 0);
  parametersChanged(store);  // (every parameter: none was seen yet)
  ok_ = ok_ && writer_.command(replay::Kind::Init);
  return true;
}

void ReplayRecorder::launch(bool in_air, const VehicleState& state) {
  ok_ = ok_ && writer_.command(replay::Kind::Arm);
  ok_ = ok_ && (in_air ? writer_.startInAir(state) : writer_.command(replay::Kind::Takeoff));
}

void ReplayRecorder::parametersChanged(const ParameterStore& store) {
  for (size_t i = 0; i < kParamCount; ++i) {
    const auto id = static_cast<ParamId>(i);
    if (store.generation(id) != generations_[i]) {
      generations_[i] = store.generation(id);
      ok_ = ok_ && writer_.parameter(kParamMeta[i].name, store.getFloat(id));
    }
  }
}

bool ReplayRecorder::close(std::string& why) {
  ok_ = ok_ && writer_.command(replay::Kind::End);
  out_.close();
  if (!ok_ || out_.fail()) {
    why = "record: write failed: " + path_;
    return false;
  }
  return true;
}

}  // namespace fullact::sitl
