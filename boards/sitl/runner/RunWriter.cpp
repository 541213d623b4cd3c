#include "RunWriter.hpp"

#include <filesystem>

namespace fullact::sitl {

namespace {

namespace fs = std::filesystem;

std::vector<LogParam> logParams(const ParameterStore& store) {
  std::vector<LogParam> out;
  for (size_t i = 0; i < kParamCount; ++i) {
    const ParamMeta& m = kParamMeta[i];
    const auto id = static_cast<ParamId>(i);
    out.push_back({m.name, m.type == ParamType::Int32, static_cast<double>(store.getFloat(id))});
  }
  return out;
}

}  // namespace

bool RunWriter::open(const std::string& out_dir, const RunInfo& info, const ParameterStore& store,
                     std::string& why) {
  info_ = info;
  out_dir_ = out_dir;
  writing_ = !out_dir.empty();
  if (!writing_) {
    return true;
  }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) {
    why = "cannot create " + out_dir + ": " + ec.message();
    return false;
  }
  FlightLogOptions lo;
  lo.csv_path = (fs::path(out_dir) / "flight.csv").string();
  lo.ulog_path = (fs::path(out_dir) / "flight.ulg").string();
  lo.info = {{"sys_name", "FullAct SITL"},
             {"ver_hw", "SITL"},
             {"fullact_scenario", info.scenario},
             {"fullact_variant", info.variant},
             {"fullact_airframe", fs::path(info.airframe).filename().string()}};
  lo.parameters = logParams(store);
  if (!log_.open(lo, why)) {
    return false;
  }
  files_ = {lo.csv_path, lo.ulog_path};
  return true;
}

bool RunWriter::parameterChanged(const ParameterStore& store, const std::string& name,
                                 double requested, uint64_t time_us, std::string& why) {
  if (!writing_) {
    return true;
  }
  ParamId id;
  if (!findParam(name.c_str(), &id)) {
    why = "log: unknown parameter " + name;
    return false;
  }
  const LogParam p{name, paramMeta(id).type == ParamType::Int32,
                   static_cast<double>(store.getFloat(id))};
  return log_.parameterChanged(p, why) &&
         log_.message(UlogLevel::Info, time_us, name + " -> " + std::to_string(requested), why);
}

bool RunWriter::waypointReached(size_t index, uint64_t time_us, std::string& why) {
  return !writing_ || log_.message(UlogLevel::Info, time_us,
                                   "waypoint " + std::to_string(index) + " reached", why);
}

bool RunWriter::write(const LogSample& sample, std::string& why) {
  return !writing_ || log_.write(sample, why);
}

bool RunWriter::finish(const Summary& summary, const ParameterStore& store, std::string& why) {
  if (!writing_) {
    return true;
  }
  if (!log_.close(why)) {
    return false;
  }
  nlohmann::ordered_json extra;
  extra["scenario"] = info_.scenario;
  extra["variant"] = info_.variant;
  extra["seed"] = info_.seed;
  extra["FA_ATT_MODE"] = store.getInt(ParamId::FA_ATT_MODE);
  extra["FA_THR_MODE"] = store.getInt(ParamId::FA_THR_MODE);
  const std::string summary_path = (fs::path(out_dir_) / "summary.json").string();
  if (!summary.writeFile(summary_path, why, extra)) {
    return false;
  }
  files_.push_back(summary_path);
  return true;
}

}  // namespace fullact::sitl
