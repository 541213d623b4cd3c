// Writer for PX4's ULog file format (https://docs.px4.io/main/en/dev_log/ulog_file_format), version
// 1, written from the specification. Host code (SITL board).
//
// File layout: header (magic "ULog" 0x01 0x12 0x35, version, start timestamp), flag bits 'B', then
// the definitions section (formats 'F', info 'I', initial parameters 'P'), then the data section
// (subscriptions 'A', data 'D', logged strings 'L', changed parameters 'P'). Every message is a
// 3-byte header (uint16 payload size, uint8 type) and a payload, little endian.
//
// Data rows are packed exactly as their format says (no implicit alignment padding: ULog readers
// sum field sizes). A row is built with UlogRow; the writer checks it against the topic's format,
// so a row with the wrong field count or type is refused instead of producing a file no reader can
// decode.
//
// Deterministic: nothing but what the caller passes ends up in the file (no wall clock, no host
// name). The writer only encodes: it appends the file's bytes to a buffer, and its owner moves them
// to the file (pending(), then clear it), so write errors are the file's to report.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace fullact::sitl {

enum class UlogType : uint8_t {
  Int8,
  UInt8,
  Int16,
  UInt16,
  Int32,
  UInt32,
  Int64,
  UInt64,
  Float,
  Double,
  Bool,
  Char,
};

// ULog's C type name ("float", "uint64_t", ...) and size in bytes.
const char* ulogTypeName(UlogType type);
size_t ulogTypeSize(UlogType type);

struct UlogField {
  UlogType type{UlogType::Float};
  std::string name;
  int array_length{0};  // 0: scalar; N > 0: fixed array type[N]
};

// One data row, packed little endian in the order of the calls.
class UlogRow {
 public:
  UlogRow& u64(uint64_t v);
  UlogRow& i64(int64_t v);
  UlogRow& u32(uint32_t v);
  UlogRow& i32(int32_t v);
  UlogRow& u16(uint16_t v);
  UlogRow& i16(int16_t v);
  UlogRow& u8(uint8_t v);
  UlogRow& i8(int8_t v);
  UlogRow& f32(float v);
  UlogRow& f64(double v);
  UlogRow& boolean(bool v);
  UlogRow& f32Array(const float* v, size_t n);

  const std::vector<uint8_t>& bytes() const { return bytes_; }
  // The scalar type of each element appended, used to check the row against its format.
  const std::vector<UlogType>& types() const { return types_; }
  void clear();

 private:
  void put(const void* p, size_t n, UlogType t);
  std::vector<uint8_t> bytes_;
  std::vector<UlogType> types_;
};

// Log level of a logged string, as syslog (the file stores ASCII '0' + level, as PX4 does).
enum class UlogLevel : uint8_t { Emerg = 0, Alert, Crit, Err, Warning, Notice, Info, Debug };

class UlogWriter {
 public:
  // Starts the file with its header and the flag bits message.
  explicit UlogWriter(uint64_t start_timestamp_us);

  UlogWriter(const UlogWriter&) = delete;
  UlogWriter& operator=(const UlogWriter&) = delete;

  // ---- definitions section (before the first subscription) -----------------------------------
  // Defines a message format. The first field must be `uint64_t timestamp` (readers index data by
  // it). Names are [A-Za-z0-9_], unique; fields unique within a format. Returns false with `error`.
  [[nodiscard]] bool addFormat(const std::string& name, const std::vector<UlogField>& fields,
                               std::string& error);
  // Information key/values: `char[len] key` strings and typed scalars.
  [[nodiscard]] bool addInfo(const std::string& key, const std::string& value, std::string& error);
  [[nodiscard]] bool addInfo(const std::string& key, int32_t value, std::string& error);
  [[nodiscard]] bool addInfo(const std::string& key, uint32_t value, std::string& error);
  [[nodiscard]] bool addInfo(const std::string& key, float value, std::string& error);

  // Parameters: before the data section these are the initial set; afterwards each call writes a
  // parameter change at that point of the log (PX4 writes 'P' messages in the data section when a
  // parameter changes; readers take the time from the data around it).
  [[nodiscard]] bool addParameter(const std::string& name, float value, std::string& error);
  [[nodiscard]] bool addParameter(const std::string& name, int32_t value, std::string& error);
  // What addParameter and writeLoggedString refuse in their arguments, for an owner that encodes
  // later (FlightLog's writer thread) but must refuse at the call.
  [[nodiscard]] static bool checkParameter(const std::string& name, bool is_int,
                                           std::string& error);
  [[nodiscard]] static bool checkLoggedString(const std::string& text, std::string& error);

  // ---- data section -----------------------------------------------------------------------------
  // Subscribes to a defined format; returns the msg_id (>= 0) or -1 with `error`. Starts the data
  // section: no more formats or info after the first subscription.
  [[nodiscard]] int addSubscription(const std::string& format_name, uint8_t multi_id,
                                    std::string& error);
  // Writes one data row. Refused when the row does not match the subscription's format.
  [[nodiscard]] bool writeData(int msg_id, const UlogRow& row, std::string& error);
  [[nodiscard]] bool writeLoggedString(UlogLevel level, uint64_t timestamp_us,
                                       const std::string& text, std::string& error);

  bool inDataSection() const { return data_section_; }
  // False on a big-endian host, where this writer would write a wrong file (it refuses every call).
  bool good() const { return good_; }
  // The bytes encoded since the owner last cleared this buffer.
  std::string& pending() { return out_; }
  const std::string& pending() const { return out_; }
  // Size in bytes of a format's packed row (0 when unknown).
  size_t formatSize(const std::string& name) const;

 private:
  struct Format {
    std::string name;
    std::vector<UlogField> fields;
    std::vector<UlogType> flat;  // one entry per scalar element, for row checks
    size_t size{0};
  };
  struct Subscription {
    size_t format{0};
  };

  void writeMessage(char type, const std::vector<uint8_t>& payload);
  void writeHeader(size_t payload_size, char type);
  bool writeKeyValue(char type, const std::string& key, const void* value, size_t size,
                     std::string& error);
  const Format* findFormat(const std::string& name) const;

  std::string out_;
  bool good_{true};
  std::vector<Format> formats_;
  std::vector<Subscription> subscriptions_;
  bool data_section_{false};
};

}  // namespace fullact::sitl
