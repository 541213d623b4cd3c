#include "log/UlogWriter.hpp"

#include <cstring>

namespace fullact::sitl {

namespace {

constexpr uint8_t kMagic[7] = {'U', 'L', 'o', 'g', 0x01, 0x12, 0x35};
constexpr uint8_t kVersion = 1;
constexpr size_t kMaxPayload = 0xFFFF;  // the message header's size field is uint16

// Appends `v` little endian. The host is assumed little endian (checked once below), so this is a
// plain copy.
template <typename T>
void appendLE(std::vector<uint8_t>& buf, T v) {
  uint8_t b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  buf.insert(buf.end(), b, b + sizeof(T));
}

bool hostLittleEndian() {
  const uint16_t one = 1;
  uint8_t b[2];
  std::memcpy(b, &one, 2);
  return b[0] == 1;
}

bool validName(const std::string& s) {
  if (s.empty()) {
    return false;
  }
  for (char c : s) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok) {
      return false;
    }
  }
  return true;
}

}  // namespace

const char* ulogTypeName(UlogType type) {
  switch (type) {
    case UlogType::Int8: return "int8_t";
    case UlogType::UInt8: return "uint8_t";
    case UlogType::Int16: return "int16_t";
    case UlogType::UInt16: return "uint16_t";
    case UlogType::Int32: return "int32_t";
    case UlogType::UInt32: return "uint32_t";
    case UlogType::Int64: return "int64_t";
    case UlogType::UInt64: return "uint64_t";
    case UlogType::Float: return "float";
    case UlogType::Double: return "double";
    case UlogType::Bool: return "bool";
    case UlogType::Char: return "char";
  }
  return "?";
}

size_t ulogTypeSize(UlogType type) {
  switch (type) {
    case UlogType::Int8:
    case UlogType::UInt8:
    case UlogType::Bool:
    case UlogType::Char: return 1;
    case UlogType::Int16:
    case UlogType::UInt16: return 2;
    case UlogType::Int32:
    case UlogType::UInt32:
    case UlogType::Float: return 4;
    case UlogType::Int64:
    case UlogType::UInt64:
    case UlogType::Double: return 8;
  }
  return 0;
}

// ---- UlogRow ----------------------------------------------------------------------------------

void UlogRow::put(const void* p, size_t n, UlogType t) {
  const auto* b = static_cast<const uint8_t*>(p);
  bytes_.insert(bytes_.end(), b, b + n);
  types_.push_back(t);
}

UlogRow& UlogRow::u64(uint64_t v) {
  put(&v, 8, UlogType::UInt64);
  return *this;
}
UlogRow& UlogRow::i64(int64_t v) {
  put(&v, 8, UlogType::Int64);
  return *this;
}
UlogRow& UlogRow::u32(uint32_t v) {
  put(&v, 4, UlogType::UInt32);
  return *this;
}
UlogRow& UlogRow::i32(int32_t v) {
  put(&v, 4, UlogType::Int32);
  return *this;
}
UlogRow& UlogRow::u16(uint16_t v) {
  put(&v, 2, UlogType::UInt16);
  return *this;
}
UlogRow& UlogRow::i16(int16_t v) {
  put(&v, 2, UlogType::Int16);
  return *this;
}
UlogRow& UlogRow::u8(uint8_t v) {
  put(&v, 1, UlogType::UInt8);
  return *this;
}
UlogRow& UlogRow::i8(int8_t v) {
  put(&v, 1, UlogType::Int8);
  return *this;
}
UlogRow& UlogRow::f32(float v) {
  put(&v, 4, UlogType::Float);
  return *this;
}
UlogRow& UlogRow::f64(double v) {
  put(&v, 8, UlogType::Double);
  return *this;
}
UlogRow& UlogRow::boolean(bool v) {
  const uint8_t b = v ? 1 : 0;
  put(&b, 1, UlogType::Bool);
  return *this;
}
UlogRow& UlogRow::f32Array(const float* v, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    f32(v[i]);
  }
  return *this;
}
void UlogRow::clear() {
  bytes_.clear();
  types_.clear();
}

// ---- UlogWriter -------------------------------------------------------------------------------

UlogWriter::UlogWriter(uint64_t start_timestamp_us) {
  if (!hostLittleEndian()) {
    // ULog is little endian and this writer copies host bytes; refuse to write a wrong file.
    good_ = false;
    return;
  }
  std::vector<uint8_t> head(kMagic, kMagic + 7);
  head.push_back(kVersion);
  appendLE<uint64_t>(head, start_timestamp_us);
  out_.append(reinterpret_cast<const char*>(head.data()), head.size());

  // Flag bits: no compatible or incompatible flags, no appended data. Must directly follow the
  // header so that readers know whether they can parse the file.
  std::vector<uint8_t> flags(8 + 8 + 3 * 8, 0);
  writeMessage('B', flags);
}

void UlogWriter::writeHeader(size_t payload_size, char type) {
  const auto size = static_cast<uint16_t>(payload_size);
  char head[3];
  std::memcpy(head, &size, 2);
  head[2] = type;
  out_.append(head, 3);
}

void UlogWriter::writeMessage(char type, const std::vector<uint8_t>& payload) {
  writeHeader(payload.size(), type);
  out_.append(reinterpret_cast<const char*>(payload.data()), payload.size());
}

const UlogWriter::Format* UlogWriter::findFormat(const std::string& name) const {
  for (const Format& f : formats_) {
    if (f.name == name) {
      return &f;
    }
  }
  return nullptr;
}

size_t UlogWriter::formatSize(const std::string& name) const {
  const Format* f = findFormat(name);
  return f ? f->size : 0;
}

bool UlogWriter::addFormat(const std::string& name, const std::vector<UlogField>& fields,
                           std::string& error) {
  if (!good_) {
    error = "ulog: this host is not little endian";
    return false;
  }
  if (data_section_) {
    error = "ulog: format '" + name + "' defined after the data section started";
    return false;
  }
  if (!validName(name)) {
    error = "ulog: invalid format name '" + name + "'";
    return false;
  }
  if (findFormat(name)) {
    error = "ulog: format '" + name + "' defined twice";
    return false;
  }
  if (fields.empty() || fields[0].name != "timestamp" || fields[0].type != UlogType::UInt64 ||
      fields[0].array_length != 0) {
    error = "ulog: format '" + name + "' must start with 'uint64_t timestamp'";
    return false;
  }
  Format f;
  f.name = name;
  std::string text = name + ":";
  for (size_t i = 0; i < fields.size(); ++i) {
    const UlogField& fd = fields[i];
    if (!validName(fd.name)) {
      error = "ulog: format '" + name + "': invalid field name '" + fd.name + "'";
      return false;
    }
    for (size_t j = 0; j < i; ++j) {
      if (fields[j].name == fd.name) {
        error = "ulog: format '" + name + "': field '" + fd.name + "' defined twice";
        return false;
      }
    }
    if (fd.array_length < 0) {
      error = "ulog: format '" + name + "': negative array length for '" + fd.name + "'";
      return false;
    }
    const size_t count = fd.array_length == 0 ? 1 : static_cast<size_t>(fd.array_length);
    f.size += count * ulogTypeSize(fd.type);
    f.flat.insert(f.flat.end(), count, fd.type);
    text += ulogTypeName(fd.type);
    if (fd.array_length > 0) {
      text += "[" + std::to_string(fd.array_length) + "]";
    }
    text += " " + fd.name + ";";
  }
  // A data message carries msg_id (2 bytes) before the row.
  if (text.size() > kMaxPayload || f.size + 2 > kMaxPayload) {
    error = "ulog: format '" + name + "' too large for one message";
    return false;
  }
  f.fields = fields;
  formats_.push_back(std::move(f));
  writeMessage('F', std::vector<uint8_t>(text.begin(), text.end()));
  return true;
}

bool UlogWriter::writeKeyValue(char type, const std::string& key, const void* value, size_t size,
                               std::string& error) {
  if (!good_) {
    error = "ulog: this host is not little endian";
    return false;
  }
  if (key.size() > 255) {
    error = "ulog: key too long: " + key;
    return false;
  }
  if (1 + key.size() + size > kMaxPayload) {
    error = "ulog: value too long for key " + key;
    return false;
  }
  std::vector<uint8_t> payload;
  payload.push_back(static_cast<uint8_t>(key.size()));
  payload.insert(payload.end(), key.begin(), key.end());
  const auto* b = static_cast<const uint8_t*>(value);
  payload.insert(payload.end(), b, b + size);
  writeMessage(type, payload);
  return true;
}

bool UlogWriter::addInfo(const std::string& key, const std::string& value, std::string& error) {
  if (data_section_) {
    error = "ulog: info '" + key + "' after the data section started";
    return false;
  }
  if (!validName(key)) {
    error = "ulog: invalid info key '" + key + "'";
    return false;
  }
  return writeKeyValue('I', "char[" + std::to_string(value.size()) + "] " + key, value.data(),
                       value.size(), error);
}

bool UlogWriter::addInfo(const std::string& key, int32_t value, std::string& error) {
  if (data_section_ || !validName(key)) {
    error = "ulog: info '" + key + "' invalid or after the data section started";
    return false;
  }
  return writeKeyValue('I', "int32_t " + key, &value, 4, error);
}

bool UlogWriter::addInfo(const std::string& key, uint32_t value, std::string& error) {
  if (data_section_ || !validName(key)) {
    error = "ulog: info '" + key + "' invalid or after the data section started";
    return false;
  }
  return writeKeyValue('I', "uint32_t " + key, &value, 4, error);
}

bool UlogWriter::addInfo(const std::string& key, float value, std::string& error) {
  if (data_section_ || !validName(key)) {
    error = "ulog: info '" + key + "' invalid or after the data section started";
    return false;
  }
  return writeKeyValue('I', "float " + key, &value, 4, error);
}

bool UlogWriter::checkParameter(const std::string& name, bool is_int, std::string& error) {
  if (!validName(name)) {
    error = "ulog: invalid parameter name '" + name + "'";
    return false;
  }
  // writeKeyValue's limit on the key "<type> <name>".
  if (name.size() + (is_int ? 8 : 6) > 255) {
    error = "ulog: key too long: " + name;
    return false;
  }
  return true;
}

bool UlogWriter::checkLoggedString(const std::string& text, std::string& error) {
  if (9 + text.size() > kMaxPayload) {
    error = "ulog: logged string too long";
    return false;
  }
  return true;
}

bool UlogWriter::addParameter(const std::string& name, float value, std::string& error) {
  return checkParameter(name, false, error) &&
         writeKeyValue('P', "float " + name, &value, 4, error);
}

bool UlogWriter::addParameter(const std::string& name, int32_t value, std::string& error) {
  return checkParameter(name, true, error) &&
         writeKeyValue('P', "int32_t " + name, &value, 4, error);
}

int UlogWriter::addSubscription(const std::string& format_name, uint8_t multi_id,
                                std::string& error) {
  if (!good_) {
    error = "ulog: this host is not little endian";
    return -1;
  }
  const Format* f = findFormat(format_name);
  if (!f) {
    error = "ulog: subscription to undefined format '" + format_name + "'";
    return -1;
  }
  if (subscriptions_.size() >= 0xFFFF) {
    error = "ulog: too many subscriptions";
    return -1;
  }
  const auto msg_id = static_cast<uint16_t>(subscriptions_.size());
  subscriptions_.push_back({static_cast<size_t>(f - formats_.data())});
  data_section_ = true;
  std::vector<uint8_t> payload;
  payload.push_back(multi_id);
  appendLE<uint16_t>(payload, msg_id);
  payload.insert(payload.end(), format_name.begin(), format_name.end());
  writeMessage('A', payload);
  return msg_id;
}

bool UlogWriter::writeData(int msg_id, const UlogRow& row, std::string& error) {
  if (!good_) {
    error = "ulog: this host is not little endian";
    return false;
  }
  if (msg_id < 0 || static_cast<size_t>(msg_id) >= subscriptions_.size()) {
    error = "ulog: data for unknown msg_id " + std::to_string(msg_id);
    return false;
  }
  const Format& f = formats_[subscriptions_[static_cast<size_t>(msg_id)].format];
  if (row.types() != f.flat) {
    error = "ulog: row does not match format '" + f.name + "' (" +
            std::to_string(row.types().size()) + " elements, " + std::to_string(f.flat.size()) +
            " expected, or a type differs)";
    return false;
  }
  // Straight into the buffer: this is the one message written per topic and sample.
  writeHeader(2 + row.bytes().size(), 'D');
  const auto id = static_cast<uint16_t>(msg_id);
  char id_bytes[2];
  std::memcpy(id_bytes, &id, 2);
  out_.append(id_bytes, 2);
  out_.append(reinterpret_cast<const char*>(row.bytes().data()), row.bytes().size());
  return true;
}

bool UlogWriter::writeLoggedString(UlogLevel level, uint64_t timestamp_us, const std::string& text,
                                   std::string& error) {
  if (!good_) {
    error = "ulog: this host is not little endian";
    return false;
  }
  if (!checkLoggedString(text, error)) {
    return false;
  }
  data_section_ = true;  // a logged string belongs to the data section
  std::vector<uint8_t> payload;
  payload.push_back(static_cast<uint8_t>('0' + static_cast<uint8_t>(level)));
  appendLE<uint64_t>(payload, timestamp_us);
  payload.insert(payload.end(), text.begin(), text.end());
  writeMessage('L', payload);
  return true;
}

}  // namespace fullact::sitl
