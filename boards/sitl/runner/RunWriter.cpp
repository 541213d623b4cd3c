#include "RunWriter.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>

#include "ParameterLayers.hpp"

namespace fullact::sitl {

namespace {

namespace fs = std::filesystem;

constexpr const char* kRunFiles[] = {"flight.csv", "flight.ulg", "summary.json"};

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
  files_.clear();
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
  // An earlier run's files, complete or not, would sit next to this run's as if they were its own.
  for (const char* name : kRunFiles) {
    for (const fs::path& p :
         {fs::path(out_dir) / name, fs::path(out_dir) / (std::string(name) + ".part")}) {
      fs::remove(p, ec);
      if (ec) {
        why = "cannot remove the earlier " + p.string() + ": " + ec.message();
        return false;
      }
    }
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
  return log_.open(lo, why);
}

bool RunWriter::parameterChanged(const std::string& name, double value, uint64_t time_us,
                                 std::string& why) {
  if (!writing_) {
    return true;
  }
  ParamId id;
  if (!findParam(name.c_str(), &id)) {
    why = "log: unknown parameter " + name;
    return false;
  }
  const LogParam p{name, paramMeta(id).type == ParamType::Int32, value};
  return log_.parameterChanged(p, why) &&
         log_.message(UlogLevel::Info, time_us, name + " -> " + paramValueText(value), why);
}

bool RunWriter::waypointReached(size_t index, uint64_t time_us, std::string& why) {
  return event(UlogLevel::Info, time_us, "waypoint " + std::to_string(index) + " reached", why);
}

bool RunWriter::event(UlogLevel level, uint64_t time_us, const std::string& text,
                      std::string& why) {
  if (sink_ && level == UlogLevel::Warning) {
    sink_(text);
  }
  return !writing_ || log_.message(level, time_us, text, why);
}

bool RunWriter::write(const LogSample& sample, std::string& why) {
  return !writing_ || log_.write(sample, why);
}

nlohmann::ordered_json RunWriter::identity(const ParameterStore& store) const {
  nlohmann::ordered_json extra;
  extra["scenario"] = info_.scenario;
  extra["variant"] = info_.variant;
  extra["seed"] = info_.seed;
  extra["FA_ATT_MODE"] = store.getInt(ParamId::FA_ATT_MODE);
  extra["FA_THR_MODE"] = store.getInt(ParamId::FA_THR_MODE);
  return extra;
}

bool RunWriter::finish(const Summary& summary, const ParameterStore& store, std::string& why) {
  if (!writing_) {
    return true;
  }
  if (!log_.close(why)) {
    fail(summary, store, why);
    return false;
  }
  files_ = {(fs::path(out_dir_) / "flight.csv").string(),
            (fs::path(out_dir_) / "flight.ulg").string()};
  nlohmann::ordered_json extra = identity(store);
  extra["complete"] = true;
  const std::string summary_path = (fs::path(out_dir_) / "summary.json").string();
  if (!summary.writeFile(summary_path, why, extra)) {
    // The logs without their summary do not say the run was complete: remove them too.
    for (const std::string& f : files_) {
      std::error_code ec;
      fs::remove(f, ec);
    }
    files_.clear();
    return false;
  }
  files_.push_back(summary_path);
  return true;
}

void RunWriter::fail(const Summary& summary, const ParameterStore& store,
                     const std::string& error) {
  if (!writing_) {
    return;
  }
  log_.abandon();
  files_.clear();
  nlohmann::ordered_json extra = identity(store);
  extra["complete"] = false;
  extra["error"] = error;
  const std::string summary_path = (fs::path(out_dir_) / "summary.json").string();
  std::string ignored;  // the run has failed already; the summary is what can still be saved
  if (summary.writeFile(summary_path, ignored, extra)) {
    files_.push_back(summary_path);
  }
}

}  // namespace fullact::sitl
