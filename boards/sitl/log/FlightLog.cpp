#include "log/FlightLog.hpp"

#include <cfloat>
#include <charconv>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <functional>
#include <mutex>
#include <thread>

namespace fullact::sitl {

namespace {

// Real: a double of the simulation; Float: a value the controller computed in float, printed as
// that float (no digits the controller never had); Int: a whole number.
enum class ColKind { Real, Float, Int };

using Euler = std::array<double, 3>;

struct Column {
  std::string name;
  ColKind kind;
  std::function<double(const LogSample&, const Euler&)> get;
};

template <size_t N>
void addVec(std::vector<Column>& cols, const std::array<const char*, N>& names,
            std::array<double, N> LogSample::*member, ColKind kind = ColKind::Real) {
  for (size_t i = 0; i < N; ++i) {
    cols.push_back(
        {names[i], kind, [member, i](const LogSample& s, const Euler&) { return (s.*member)[i]; }});
  }
}

// A double as ULog's float32: beyond float's range it is an infinity (a plain cast would be
// undefined behaviour).
float toFloat(double v) {
  if (std::fabs(v) <= static_cast<double>(FLT_MAX) || std::isnan(v)) {
    return static_cast<float>(v);
  }
  return v > 0 ? std::numeric_limits<float>::infinity() : -std::numeric_limits<float>::infinity();
}

// The single definition of the CSV layout: header and rows are both generated from it.
const std::vector<Column>& columns() {
  static const std::vector<Column> cols = [] {
    std::vector<Column> c;
    c.push_back({"time_us", ColKind::Int,
                 [](const LogSample& s, const Euler&) { return static_cast<double>(s.time_us); }});
    // A quotient, not a product with 1e-6: 70000 us is then exactly the double nearest 0.07 s.
    c.push_back({"t_s", ColKind::Real, [](const LogSample& s, const Euler&) {
                   return static_cast<double>(s.time_us) / 1e6;
                 }});
    c.push_back({"flying", ColKind::Int,
                 [](const LogSample& s, const Euler&) { return s.flying ? 1.0 : 0.0; }});
    addVec<3>(c, {"x", "y", "z"}, &LogSample::position);
    addVec<3>(c, {"vx", "vy", "vz"}, &LogSample::velocity);
    addVec<4>(c, {"qw", "qx", "qy", "qz"}, &LogSample::q);
    c.push_back({"roll", ColKind::Real, [](const LogSample&, const Euler& e) { return e[0]; }});
    c.push_back({"pitch", ColKind::Real, [](const LogSample&, const Euler& e) { return e[1]; }});
    c.push_back({"yaw", ColKind::Real, [](const LogSample&, const Euler& e) { return e[2]; }});
    addVec<3>(c, {"rollspeed", "pitchspeed", "yawspeed"}, &LogSample::rates);
    addVec<4>(c, {"qd_w", "qd_x", "qd_y", "qd_z"}, &LogSample::q_sp, ColKind::Float);
    c.push_back(
        {"roll_sp", ColKind::Float, [](const LogSample& s, const Euler&) { return s.roll_sp; }});
    c.push_back(
        {"pitch_sp", ColKind::Float, [](const LogSample& s, const Euler&) { return s.pitch_sp; }});
    c.push_back(
        {"yaw_sp", ColKind::Float, [](const LogSample& s, const Euler&) { return s.yaw_sp; }});
    addVec<3>(c, {"thrust_sp_x", "thrust_sp_y", "thrust_sp_z"}, &LogSample::thrust_sp_body,
              ColKind::Float);
    addVec<3>(c, {"torque_sp_x", "torque_sp_y", "torque_sp_z"}, &LogSample::torque_sp,
              ColKind::Float);
    c.push_back({"motor_count", ColKind::Int, [](const LogSample& s, const Euler&) {
                   return static_cast<double>(s.motor_count);
                 }});
    for (int i = 0; i < LogSample::kMaxMotors; ++i) {
      c.push_back(
          {"motor_" + std::to_string(i), ColKind::Float, [i](const LogSample& s, const Euler&) {
             return i < s.motor_count ? s.motors[static_cast<size_t>(i)] : LogSample::kNaN;
           }});
    }
    c.push_back({"att_mode", ColKind::Int, [](const LogSample& s, const Euler&) {
                   return static_cast<double>(s.att_strategy);
                 }});
    c.push_back({"thr_mode", ColKind::Int, [](const LogSample& s, const Euler&) {
                   return static_cast<double>(s.thr_strategy);
                 }});
    c.push_back({"tilt", ColKind::Real, [](const LogSample& s, const Euler&) { return s.tilt; }});
    c.push_back(
        {"tilt_dir", ColKind::Real, [](const LogSample& s, const Euler&) { return s.tilt_dir; }});
    c.push_back(
        {"tilt_sp", ColKind::Float, [](const LogSample& s, const Euler&) { return s.tilt_sp; }});
    c.push_back({"lat_bounded", ColKind::Int,
                 [](const LogSample& s, const Euler&) { return s.lat_bounded ? 1.0 : 0.0; }});
    c.push_back({"saturated", ColKind::Int,
                 [](const LogSample& s, const Euler&) { return s.saturated ? 1.0 : 0.0; }});
    c.push_back({"lat_thrust", ColKind::Float,
                 [](const LogSample& s, const Euler&) { return s.lat_thrust; }});
    addVec<3>(c, {"f_des_x", "f_des_y", "f_des_z"}, &LogSample::f_des, ColKind::Float);
    addVec<3>(c, {"pos_sp_x", "pos_sp_y", "pos_sp_z"}, &LogSample::pos_sp);
    c.push_back({"pos_sp_yaw", ColKind::Real,
                 [](const LogSample& s, const Euler&) { return s.pos_sp_yaw; }});
    c.push_back({"wp_index", ColKind::Int, [](const LogSample& s, const Euler&) {
                   return static_cast<double>(s.waypoint_index);
                 }});
    addVec<3>(c, {"wind_x", "wind_y", "wind_z"}, &LogSample::wind);
    addVec<3>(c, {"contact_fx", "contact_fy", "contact_fz"}, &LogSample::contact_force);
    c.push_back({"guard", ColKind::Int,
                 [](const LogSample& s, const Euler&) { return s.guard_active ? 1.0 : 0.0; }});
    c.push_back({"guard_dev", ColKind::Real,
                 [](const LogSample& s, const Euler&) { return s.guard_deviation; }});
    c.push_back({"push_limited", ColKind::Int,
                 [](const LogSample& s, const Euler&) { return s.push_limited ? 1.0 : 0.0; }});
    return c;
  }();
  return cols;
}

// The longest text of one number (a double's shortest form has at most 24 characters).
constexpr size_t kMaxNumberChars = 32;

// The shortest text that reads back to the same value (std::to_chars), so the same numbers always
// give the same bytes; NaN's sign and zero's sign are dropped. Writes at `at` (room for
// kMaxNumberChars) and returns the end.
char* putNumber(char* at, double v, ColKind kind) {
  char* const end = at + kMaxNumberChars;
  if (std::isnan(v)) {
    std::memcpy(at, "nan", 3);
    return at + 3;
  }
  if (std::isinf(v)) {
    std::memcpy(at, v > 0 ? "inf" : "-inf", v > 0 ? 3 : 4);
    return at + (v > 0 ? 3 : 4);
  }
  if (v == 0.0) {
    *at = '0';
    return at + 1;
  }
  if ((kind == ColKind::Int && std::fabs(v) < 9.0e18) ||
      (std::fabs(v) < 1e5 && v == std::trunc(v))) {
    // Whole numbers below 1e5 are their digits in the shortest form too, and cheaper this way.
    return std::to_chars(at, end, static_cast<int64_t>(v)).ptr;
  }
  if (kind == ColKind::Float && std::fabs(v) <= static_cast<double>(FLT_MAX)) {
    return std::to_chars(at, end, static_cast<float>(v)).ptr;
  }
  return std::to_chars(at, end, v).ptr;
}

UlogField f32(const char* name, int n = 0) { return {UlogType::Float, name, n}; }
UlogField u64(const char* name) { return {UlogType::UInt64, name, 0}; }
UlogField boolean(const char* name) { return {UlogType::Bool, name, 0}; }
UlogField u8(const char* name) { return {UlogType::UInt8, name, 0}; }
UlogField i32(const char* name) { return {UlogType::Int32, name, 0}; }
UlogField u16(const char* name) { return {UlogType::UInt16, name, 0}; }

template <size_t N>
void putArray(UlogRow& row, const std::array<double, N>& a) {
  for (double v : a) {
    row.f32(toFloat(v));
  }
}

}  // namespace

// msg_ids of the subscriptions, in the order they were added.
struct FlightLog::Topics {
  int local_position{-1};
  int attitude{-1};
  int angular_velocity{-1};
  int attitude_setpoint{-1};
  int thrust_setpoint{-1};
  int torque_setpoint{-1};
  int motors{-1};
  int position_setpoint{-1};
  int status{-1};
  int sim{-1};
  int envelope{-1};
};

// A ULog parameter change or logged string, in its place among the samples.
struct UlogEvent {
  size_t before{0};  // the index, in its batch, of the sample it precedes
  bool is_param{false};
  LogParam param;
  UlogLevel level{UlogLevel::Info};
  uint64_t time_us{0};
  std::string text;
};

// The writer: formats the samples' CSV rows and ULog messages and writes both files, on its own
// thread. The owner hands over batches (in order) of samples and of the ULog's parameter changes
// and logged strings, each placed before the sample it preceded; the thread takes them in the
// same order, so the bytes do not depend on the timing. At most kMaxBatches wait: a slower disk
// holds the owner back instead of growing the queue.
class FlightLog::WriterThread {
 public:
  static constexpr size_t kBatch = 64;       // samples (or ULog events) per handover
  static constexpr size_t kMaxBatches = 16;  // waiting at most

  // `csv` and `ulog` may each be null (no such file); `writer` and `topics` belong to `ulog`. After
  // this, only the thread touches them, until finish() or the destructor has stopped it.
  WriterThread(board::OutputFile* csv, board::OutputFile* ulog, UlogWriter* writer,
               const Topics* topics)
      : csv_(csv), ulog_(ulog), writer_(writer), topics_(topics), thread_([this] { run(); }) {
    batch_.samples.reserve(kBatch);
  }
  ~WriterThread() { stop(true); }
  WriterThread(const WriterThread&) = delete;
  WriterThread& operator=(const WriterThread&) = delete;

  // Queues a sample; false with the thread's first write error once it has one.
  bool add(const LogSample& sample, std::string& error) {
    batch_.samples.push_back(sample);
    return batch_.samples.size() < kBatch || handOver(error);
  }
  // Queues a ULog parameter change or logged string (arguments checked by the caller).
  bool add(UlogEvent event, std::string& error) {
    event.before = batch_.samples.size();
    batch_.events.push_back(std::move(event));
    return batch_.events.size() < kBatch || handOver(error);
  }
  // Hands over what is left, waits for everything to be written; false with the first error.
  bool finish(std::string& error) {
    const bool handed = handOver(error);
    stop(false);
    if (!error_.empty()) {
      error = error_;
      return false;
    }
    return handed;
  }

 private:
  struct Batch {
    std::vector<LogSample> samples;
    std::vector<UlogEvent> events;  // in order; each before samples[event.before]
  };

  bool handOver(std::string& error) {
    std::unique_lock<std::mutex> lock(mutex_);
    space_.wait(lock, [this] { return queue_.size() < kMaxBatches || !error_.empty(); });
    if (!error_.empty()) {
      error = error_;
      batch_ = {};
      return false;
    }
    if (!batch_.samples.empty() || !batch_.events.empty()) {
      queue_.push_back(std::move(batch_));
      // A written batch's storage again: no allocation, and no memory handed back and forth to the
      // system (each costs a TLB flush on every core) per batch.
      if (spare_.empty()) {
        batch_ = {};
        batch_.samples.reserve(kBatch);
      } else {
        batch_ = std::move(spare_.back());
        spare_.pop_back();
      }
      work_.notify_one();
    }
    return true;
  }

  // `drop`: what is still queued is not written (the log is being abandoned).
  void stop(bool drop) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stopping_) {
        return;
      }
      stopping_ = true;
      if (drop) {
        queue_.clear();
      }
    }
    work_.notify_one();
    thread_.join();
  }

  void run() {
    for (;;) {
      Batch batch;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        work_.wait(lock, [this] { return !queue_.empty() || stopping_; });
        if (queue_.empty()) {
          return;  // stopping, everything written
        }
        batch = std::move(queue_.front());
        queue_.erase(queue_.begin());
      }
      space_.notify_one();
      std::string why;
      const bool ok = write(batch, why);
      std::lock_guard<std::mutex> lock(mutex_);
      if (!ok) {
        error_ = why;
        queue_.clear();
        space_.notify_one();
        return;
      }
      batch.samples.clear();
      batch.events.clear();
      spare_.push_back(std::move(batch));
    }
  }

  bool write(const Batch& batch, std::string& why) {
    text_.clear();
    size_t e = 0;
    for (size_t i = 0; i < batch.samples.size(); ++i) {
      for (; e < batch.events.size() && batch.events[e].before == i; ++e) {
        if (!writeEvent(batch.events[e], why)) {
          return false;
        }
      }
      if (csv_ != nullptr) {
        appendCsvRow(batch.samples[i], text_, &cells_);
        text_ += '\n';
      }
      if (ulog_ != nullptr && !writeUlog(batch.samples[i], why)) {
        return false;
      }
    }
    for (; e < batch.events.size(); ++e) {
      if (!writeEvent(batch.events[e], why)) {
        return false;
      }
    }
    if (csv_ != nullptr && !csv_->write(text_, why)) {
      return false;
    }
    if (ulog_ == nullptr) {
      return true;
    }
    std::string& bytes = writer_->pending();
    const bool ok = ulog_->write(bytes, why);
    bytes.clear();
    return ok;
  }

  bool writeEvent(const UlogEvent& e, std::string& why) {
    if (!e.is_param) {
      return writer_->writeLoggedString(e.level, e.time_us, e.text, why);
    }
    return e.param.is_int
               ? writer_->addParameter(e.param.name, static_cast<int32_t>(e.param.value), why)
               : writer_->addParameter(e.param.name, toFloat(e.param.value), why);
  }

  bool writeUlog(const LogSample& s, std::string& error);

  board::OutputFile* const csv_;
  board::OutputFile* const ulog_;
  UlogWriter* const writer_;
  const Topics* const topics_;
  // The thread's own: the CSV cells kept from row to row, the batch's text, the ULog row.
  std::vector<CsvCell> cells_;
  std::string text_;
  UlogRow row_;
  Batch batch_;  // the owner's, filling
  std::mutex mutex_;
  std::condition_variable work_;   // a batch is queued, or stop
  std::condition_variable space_;  // a batch was taken, or a write failed
  std::vector<Batch> queue_;
  std::vector<Batch> spare_;  // written, cleared, kept for reuse
  std::string error_;         // the thread's first error
  bool stopping_{false};
  std::thread thread_;  // last: starts once everything above is constructed
};

FlightLog::FlightLog() = default;
// A log never closed was not finished: its files go (OutputFile removes them).
FlightLog::~FlightLog() = default;

std::vector<std::string> FlightLog::csvColumns() {
  std::vector<std::string> names;
  for (const Column& c : columns()) {
    names.push_back(c.name);
  }
  return names;
}

std::string FlightLog::csvRow(const LogSample& sample) {
  std::string row;
  appendCsvRow(sample, row);
  return row;
}

void FlightLog::appendCsvRow(const LogSample& sample, std::string& out,
                             std::vector<CsvCell>* cells) {
  const Euler e = eulerZYX(sample.q);
  const std::vector<Column>& cols = columns();
  if (cells != nullptr) {
    cells->resize(cols.size());
  }
  static_assert(sizeof(CsvCell::text) >= kMaxNumberChars - 1, "a cell holds any number's text");
  // Numbers go to a buffer appended when nearly full (once per row for today's columns).
  char buf[2048];
  char* at = buf;
  for (size_t i = 0; i < cols.size(); ++i) {
    if (static_cast<size_t>(buf + sizeof buf - at) < kMaxNumberChars + 1) {
      out.append(buf, static_cast<size_t>(at - buf));
      at = buf;
    }
    if (i > 0) {
      *at++ = ',';
    }
    const double v = cols[i].get(sample, e);
    if (cells == nullptr) {
      at = putNumber(at, v, cols[i].kind);
      continue;
    }
    // About half the values repeat the row before (flags, set points, modes): copied, not
    // formatted.
    CsvCell& cell = (*cells)[i];
    uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    if (cell.size == 0 || cell.bits != bits) {
      char* const end = putNumber(at, v, cols[i].kind);
      cell.bits = bits;
      cell.size = static_cast<uint8_t>(end - at);
      std::memcpy(cell.text, at, cell.size);
      at = end;
    } else {
      std::memcpy(at, cell.text, cell.size);
      at += cell.size;
    }
  }
  out.append(buf, static_cast<size_t>(at - buf));
}

bool FlightLog::open(const FlightLogOptions& options, std::string& error) {
  if (open_) {
    error = "flight log already open";
    return false;
  }
  samples_ = 0;
  last_time_us_ = 0;
  has_csv_ = !options.csv_path.empty();
  bool ok = true;
  if (has_csv_) {
    const std::vector<std::string> names = csvColumns();
    std::string header;
    for (size_t i = 0; i < names.size(); ++i) {
      header += (i ? "," : "") + names[i];
    }
    header += '\n';
    ok = csv_.open(options.csv_path, error) && csv_.write(header, error);
  }
  ok = ok && (options.ulog_path.empty() || openUlog(options, error));
  if (!ok) {
    abandon();
    return false;
  }
  if (has_csv_ || ulog_) {
    writer_ = std::make_unique<WriterThread>(
        has_csv_ ? &csv_ : nullptr, ulog_ ? &ulog_file_ : nullptr, ulog_.get(), topics_.get());
  }
  open_ = true;
  return true;
}

bool FlightLog::drainUlog(std::string& error) {
  std::string& bytes = ulog_->pending();
  const bool ok = ulog_file_.write(bytes, error);
  bytes.clear();
  return ok;
}

void FlightLog::abandon() {
  open_ = false;
  writer_.reset();  // stops the thread before its files go
  csv_.abandon();
  ulog_file_.abandon();
  ulog_.reset();
  topics_.reset();
}

bool FlightLog::openUlog(const FlightLogOptions& options, std::string& error) {
  {
    if (!ulog_file_.open(options.ulog_path, error)) {
      return false;
    }
    ulog_ = std::make_unique<UlogWriter>(options.start_time_us);
    UlogWriter& w = *ulog_;
    // Field names follow PX4's uORB messages (msg/*.msg) so PX4 tools find them; the FullAct topics
    // follow the same style.
    const std::vector<std::pair<std::string, std::vector<UlogField>>> formats = {
        {"vehicle_local_position",
         {u64("timestamp"), u64("timestamp_sample"), f32("x"), f32("y"), f32("z"), f32("vx"),
          f32("vy"), f32("vz"), f32("heading"), boolean("xy_valid"), boolean("z_valid"),
          boolean("v_xy_valid"), boolean("v_z_valid")}},
        {"vehicle_attitude", {u64("timestamp"), u64("timestamp_sample"), f32("q", 4)}},
        {"vehicle_angular_velocity", {u64("timestamp"), u64("timestamp_sample"), f32("xyz", 3)}},
        {"vehicle_attitude_setpoint",
         {u64("timestamp"), f32("roll_body"), f32("pitch_body"), f32("yaw_body"), f32("q_d", 4),
          f32("thrust_body", 3)}},
        {"vehicle_thrust_setpoint", {u64("timestamp"), u64("timestamp_sample"), f32("xyz", 3)}},
        {"vehicle_torque_setpoint", {u64("timestamp"), u64("timestamp_sample"), f32("xyz", 3)}},
        {"actuator_motors",
         {u64("timestamp"), u64("timestamp_sample"), f32("control", LogSample::kMaxMotors),
          u16("reversible_flags")}},
        {"vehicle_local_position_setpoint",
         {u64("timestamp"), f32("x"), f32("y"), f32("z"), f32("yaw")}},
        {"fullact_status",
         {u64("timestamp"), f32("f_des", 3), f32("tilt"), f32("tilt_direction"),
          f32("tilt_setpoint"), f32("lateral_thrust"), i32("waypoint_index"),
          u8("attitude_strategy"), u8("thrust_strategy"), boolean("lateral_thrust_bounded"),
          boolean("saturated")}},
        {"fullact_sim", {u64("timestamp"), f32("wind", 3), f32("contact_force", 3)}},
        {"fullact_envelope",
         {u64("timestamp"), f32("guard_deviation"), boolean("guard_active"),
          boolean("push_limited")}},
    };
    for (const auto& f : formats) {
      if (!w.addFormat(f.first, f.second, error)) {
        return false;
      }
    }
    bool has_sys_name = false;
    bool has_ver_hw = false;
    for (const auto& kv : options.info) {
      has_sys_name = has_sys_name || kv.first == "sys_name";
      has_ver_hw = has_ver_hw || kv.first == "ver_hw";
      if (!w.addInfo(kv.first, kv.second, error)) {
        return false;
      }
    }
    if (!has_sys_name && !w.addInfo("sys_name", std::string("FullAct SITL"), error)) {
      return false;
    }
    if (!has_ver_hw && !w.addInfo("ver_hw", std::string("SITL"), error)) {
      return false;
    }
    for (const LogParam& p : options.parameters) {
      const bool ok = p.is_int ? w.addParameter(p.name, static_cast<int32_t>(p.value), error)
                               : w.addParameter(p.name, static_cast<float>(p.value), error);
      if (!ok) {
        return false;
      }
    }
    topics_ = std::make_unique<Topics>();
    Topics& t = *topics_;
    int* ids[] = {&t.local_position,   &t.attitude,
                  &t.angular_velocity, &t.attitude_setpoint,
                  &t.thrust_setpoint,  &t.torque_setpoint,
                  &t.motors,           &t.position_setpoint,
                  &t.status,           &t.sim,
                  &t.envelope};
    for (size_t i = 0; i < formats.size(); ++i) {
      *ids[i] = w.addSubscription(formats[i].first, 0, error);
      if (*ids[i] < 0) {
        return false;
      }
    }
  }
  return drainUlog(error);
}

bool FlightLog::WriterThread::writeUlog(const LogSample& s, std::string& error) {
  UlogWriter& w = *writer_;
  const Topics& t = *topics_;
  const uint64_t ts = s.time_us;
  UlogRow& r = row_;
  r.clear();

  r.u64(ts).u64(ts);
  putArray(r, s.position);
  putArray(r, s.velocity);
  r.f32(toFloat(eulerZYX(s.q)[2]));
  r.boolean(true).boolean(true).boolean(true).boolean(true);  // truth: always valid
  if (!w.writeData(t.local_position, r, error)) return false;

  r.clear();
  r.u64(ts).u64(ts);
  putArray(r, s.q);
  if (!w.writeData(t.attitude, r, error)) return false;

  r.clear();
  r.u64(ts).u64(ts);
  putArray(r, s.rates);
  if (!w.writeData(t.angular_velocity, r, error)) return false;

  r.clear();
  r.u64(ts).f32(toFloat(s.roll_sp)).f32(toFloat(s.pitch_sp));
  r.f32(toFloat(s.yaw_sp));
  putArray(r, s.q_sp);
  putArray(r, s.thrust_sp_body);
  if (!w.writeData(t.attitude_setpoint, r, error)) return false;

  r.clear();
  r.u64(ts).u64(ts);
  putArray(r, s.thrust_sp_body);
  if (!w.writeData(t.thrust_setpoint, r, error)) return false;

  r.clear();
  r.u64(ts).u64(ts);
  putArray(r, s.torque_sp);
  if (!w.writeData(t.torque_setpoint, r, error)) return false;

  r.clear();
  r.u64(ts).u64(ts);
  for (int i = 0; i < LogSample::kMaxMotors; ++i) {
    r.f32(i < s.motor_count ? toFloat(s.motors[static_cast<size_t>(i)])
                            : std::numeric_limits<float>::quiet_NaN());
  }
  r.u16(0);
  if (!w.writeData(t.motors, r, error)) return false;

  r.clear();
  r.u64(ts);
  putArray(r, s.pos_sp);
  r.f32(toFloat(s.pos_sp_yaw));
  if (!w.writeData(t.position_setpoint, r, error)) return false;

  r.clear();
  r.u64(ts);
  putArray(r, s.f_des);
  r.f32(toFloat(s.tilt)).f32(toFloat(s.tilt_dir));
  r.f32(toFloat(s.tilt_sp)).f32(toFloat(s.lat_thrust));
  r.i32(s.waypoint_index);
  r.u8(static_cast<uint8_t>(s.att_strategy)).u8(static_cast<uint8_t>(s.thr_strategy));
  r.boolean(s.lat_bounded).boolean(s.saturated);
  if (!w.writeData(t.status, r, error)) return false;

  r.clear();
  r.u64(ts);
  putArray(r, s.wind);
  putArray(r, s.contact_force);
  if (!w.writeData(t.sim, r, error)) return false;

  r.clear();
  r.u64(ts);
  r.f32(static_cast<float>(s.guard_deviation));
  r.boolean(s.guard_active).boolean(s.push_limited);
  return w.writeData(t.envelope, r, error);
}

bool FlightLog::write(const LogSample& sample, std::string& error) {
  if (!open_) {
    error = "flight log not open";
    return false;
  }
  if (samples_ > 0 && sample.time_us < last_time_us_) {
    error = "flight log: sample time " + std::to_string(sample.time_us) +
            " us before the previous " + std::to_string(last_time_us_) + " us";
    return false;
  }
  if (sample.motor_count < 0 || sample.motor_count > LogSample::kMaxMotors) {
    error = "flight log: motor_count " + std::to_string(sample.motor_count) + " outside [0, 12]";
    return false;
  }
  if (writer_ && !writer_->add(sample, error)) {
    return false;
  }
  last_time_us_ = sample.time_us;
  ++samples_;
  return true;
}

bool FlightLog::parameterChanged(const LogParam& p, std::string& error) {
  if (!open_) {
    error = "flight log not open";
    return false;
  }
  if (!ulog_) {
    return true;
  }
  if (!UlogWriter::checkParameter(p.name, p.is_int, error)) {
    return false;
  }
  UlogEvent e;
  e.is_param = true;
  e.param = p;
  return writer_->add(std::move(e), error);
}

bool FlightLog::message(UlogLevel level, uint64_t time_us, const std::string& text,
                        std::string& error) {
  if (!open_) {
    error = "flight log not open";
    return false;
  }
  if (!ulog_) {
    return true;
  }
  if (!UlogWriter::checkLoggedString(text, error)) {
    return false;
  }
  UlogEvent e;
  e.level = level;
  e.time_us = time_us;
  e.text = text;
  return writer_->add(std::move(e), error);
}

bool FlightLog::close(std::string& error) {
  if (!open_) {
    error = "flight log not open";
    return false;
  }
  const bool written = !writer_ || writer_->finish(error);
  const bool csv_done = written && (!has_csv_ || csv_.commit(error));
  const bool ok = csv_done && (!ulog_ || ulog_file_.commit(error));
  if (!ok && has_csv_ && csv_done) {
    // One file without the other is not a log of the run: remove the one renamed already.
    std::remove(csv_.path().c_str());
  }
  abandon();
  return ok;
}

}  // namespace fullact::sitl
