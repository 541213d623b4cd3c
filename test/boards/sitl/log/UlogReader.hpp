// Minimal ULog reader for the tests, written independently of UlogWriter from the specification:
// it checks the structure strictly (magic, flag bits first, definitions before data, every data
// message exactly as long as its format) and decodes rows into doubles per field element.
#pragma once

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace ulog_test {

struct Field {
  std::string type;  // "float", "uint64_t", ...
  std::string name;
  int count{1};  // array length, 1 for scalars
  bool is_array{false};
};

struct Format {
  std::string name;
  std::vector<Field> fields;
  size_t size{0};
};

struct Row {
  std::map<std::string, std::vector<double>> values;  // field name -> elements
  uint64_t timestamp{0};
};

struct Param {
  std::string type;
  double value{0};
  bool in_data_section{false};
  size_t data_rows_before{0};  // data messages seen before this parameter message
};

struct LogString {
  uint8_t level{0};
  uint64_t timestamp{0};
  std::string text;
};

struct File {
  uint8_t version{0};
  uint64_t start_timestamp{0};
  std::map<std::string, Format> formats;
  std::vector<std::string> format_order;
  std::map<std::string, std::string> info;  // strings; numbers as decimal text
  std::vector<std::pair<std::string, Param>> params;
  std::map<uint16_t, std::string> subscriptions;  // msg_id -> format name
  std::map<std::string, std::vector<Row>> data;   // format name -> rows in file order
  std::vector<LogString> strings;
  size_t data_messages{0};
};

inline size_t typeSize(const std::string& t) {
  if (t == "int8_t" || t == "uint8_t" || t == "bool" || t == "char") return 1;
  if (t == "int16_t" || t == "uint16_t") return 2;
  if (t == "int32_t" || t == "uint32_t" || t == "float") return 4;
  if (t == "int64_t" || t == "uint64_t" || t == "double") return 8;
  return 0;
}

template <typename T>
T get(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

inline double decode(const std::string& t, const uint8_t* p) {
  if (t == "int8_t") return get<int8_t>(p);
  if (t == "uint8_t" || t == "bool" || t == "char") return get<uint8_t>(p);
  if (t == "int16_t") return get<int16_t>(p);
  if (t == "uint16_t") return get<uint16_t>(p);
  if (t == "int32_t") return get<int32_t>(p);
  if (t == "uint32_t") return get<uint32_t>(p);
  if (t == "int64_t") return static_cast<double>(get<int64_t>(p));
  if (t == "uint64_t") return static_cast<double>(get<uint64_t>(p));
  if (t == "float") return get<float>(p);
  if (t == "double") return get<double>(p);
  return 0;
}

// "float[4] q" -> Field. Returns false on syntax errors.
inline bool parseField(const std::string& s, Field& f) {
  const size_t sp = s.find(' ');
  if (sp == std::string::npos || sp == 0 || sp + 1 >= s.size()) return false;
  std::string type = s.substr(0, sp);
  f.name = s.substr(sp + 1);
  const size_t br = type.find('[');
  if (br != std::string::npos) {
    if (type.back() != ']') return false;
    f.count = std::stoi(type.substr(br + 1, type.size() - br - 2));
    f.is_array = true;
    type = type.substr(0, br);
  }
  f.type = type;
  // An empty string (char[0], e.g. the plain scenario's variant) is a valid array.
  return typeSize(type) > 0 && (f.count > 0 || (f.is_array && f.count == 0));
}

// Parses `bytes`; on failure returns false with a message naming the offset.
inline bool parse(const std::vector<uint8_t>& bytes, File& out, std::string& error) {
  static const uint8_t magic[7] = {'U', 'L', 'o', 'g', 0x01, 0x12, 0x35};
  if (bytes.size() < 16 || std::memcmp(bytes.data(), magic, 7) != 0) {
    error = "bad magic";
    return false;
  }
  out.version = bytes[7];
  out.start_timestamp = get<uint64_t>(&bytes[8]);
  size_t pos = 16;
  bool first = true;
  bool data_section = false;
  while (pos < bytes.size()) {
    if (bytes.size() - pos < 3) {
      error = "truncated message header at " + std::to_string(pos);
      return false;
    }
    const uint16_t size = get<uint16_t>(&bytes[pos]);
    const char type = static_cast<char>(bytes[pos + 2]);
    const uint8_t* p = &bytes[pos + 3];
    if (pos + 3 + size > bytes.size()) {
      error = "truncated message at " + std::to_string(pos);
      return false;
    }
    if (first && type != 'B') {
      error = "first message is not flag bits";
      return false;
    }
    const bool definition_type = type == 'F' || type == 'I' || type == 'B';
    if (data_section && definition_type) {
      error = std::string("definition message '") + type + "' in the data section at " +
              std::to_string(pos);
      return false;
    }
    switch (type) {
      case 'B':
        if (!first || size != 40) {
          error = "bad flag bits";
          return false;
        }
        for (int i = 0; i < 8; ++i) {
          if (p[8 + i] != 0) {
            error = "incompatible flag set";
            return false;
          }
        }
        break;
      case 'F': {
        const std::string text(reinterpret_cast<const char*>(p), size);
        const size_t colon = text.find(':');
        if (colon == std::string::npos) {
          error = "format without ':'";
          return false;
        }
        Format f;
        f.name = text.substr(0, colon);
        std::string rest = text.substr(colon + 1);
        size_t start = 0;
        while (start < rest.size()) {
          const size_t semi = rest.find(';', start);
          if (semi == std::string::npos) {
            error = "format field without ';' in " + f.name;
            return false;
          }
          Field fd;
          if (!parseField(rest.substr(start, semi - start), fd)) {
            error = "bad field '" + rest.substr(start, semi - start) + "' in " + f.name;
            return false;
          }
          f.size += typeSize(fd.type) * static_cast<size_t>(fd.count);
          f.fields.push_back(fd);
          start = semi + 1;
        }
        if (out.formats.count(f.name)) {
          error = "format defined twice: " + f.name;
          return false;
        }
        out.format_order.push_back(f.name);
        out.formats[f.name] = f;
        break;
      }
      case 'I':
      case 'P': {
        const uint8_t klen = p[0];
        if (1u + klen > size) {
          error = "key longer than message";
          return false;
        }
        Field key;
        if (!parseField(std::string(reinterpret_cast<const char*>(p + 1), klen), key)) {
          error = "bad key";
          return false;
        }
        const size_t vlen = size - 1u - klen;
        const uint8_t* v = p + 1 + klen;
        if (vlen != typeSize(key.type) * static_cast<size_t>(key.count)) {
          error = "value size mismatch for " + key.name;
          return false;
        }
        if (type == 'I') {
          if (key.type == "char") {
            out.info[key.name] = std::string(reinterpret_cast<const char*>(v), vlen);
          } else {
            std::ostringstream os;
            os << decode(key.type, v);
            out.info[key.name] = os.str();
          }
        } else {
          if (key.is_array || (key.type != "float" && key.type != "int32_t")) {
            error = "parameter of type " + key.type;
            return false;
          }
          out.params.push_back(
              {key.name, {key.type, decode(key.type, v), data_section, out.data_messages}});
        }
        break;
      }
      case 'A': {
        data_section = true;
        const uint16_t id = get<uint16_t>(p + 1);
        const std::string name(reinterpret_cast<const char*>(p + 3), size - 3u);
        if (!out.formats.count(name)) {
          error = "subscription to unknown format " + name;
          return false;
        }
        if (out.subscriptions.count(id)) {
          error = "msg_id used twice";
          return false;
        }
        out.subscriptions[id] = name;
        break;
      }
      case 'D': {
        data_section = true;
        const uint16_t id = get<uint16_t>(p);
        auto it = out.subscriptions.find(id);
        if (it == out.subscriptions.end()) {
          error = "data for unknown msg_id " + std::to_string(id);
          return false;
        }
        const Format& f = out.formats[it->second];
        if (size != 2 + f.size) {
          error = "data size " + std::to_string(size) + " != 2 + " + std::to_string(f.size) +
                  " for " + f.name;
          return false;
        }
        Row row;
        const uint8_t* q = p + 2;
        for (const Field& fd : f.fields) {
          std::vector<double> vals;
          for (int i = 0; i < fd.count; ++i) {
            vals.push_back(decode(fd.type, q));
            q += typeSize(fd.type);
          }
          row.values[fd.name] = vals;
        }
        row.timestamp = get<uint64_t>(p + 2);
        out.data[f.name].push_back(row);
        ++out.data_messages;
        break;
      }
      case 'L': {
        data_section = true;
        if (size < 9) {
          error = "short logged string";
          return false;
        }
        out.strings.push_back({p[0], get<uint64_t>(p + 1),
                               std::string(reinterpret_cast<const char*>(p + 9), size - 9u)});
        break;
      }
      default: error = std::string("unexpected message type '") + type + "'"; return false;
    }
    first = false;
    pos += 3u + size;
  }
  return true;
}

inline std::vector<uint8_t> readBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(f)),
                              std::istreambuf_iterator<char>());
}

}  // namespace ulog_test
