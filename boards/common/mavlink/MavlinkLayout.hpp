// MAVLink 2 message layout, derived at compile time from a message's fields in the XML's order:
// the wire order (fields sorted by type size, largest first, stable; extension fields last in XML
// order), every field's offset, the payload lengths and CRC_EXTRA (X.25 CRC of the message name and
// of each base field's type, name and array length, folded to one byte).
//
// Firmware-safe: constexpr, no heap, no exceptions, no I/O.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace fullact::mavlink {

enum class FieldType : uint8_t { U8, I8, U16, I16, U32, I32, U64, I64, F32, F64, Char };

struct FieldDef {
  const char* name;
  FieldType type;
  uint8_t count;  // 1 for a scalar, else the array length
  bool extension;
};

constexpr uint8_t typeSize(FieldType t) {
  switch (t) {
    case FieldType::U8:
    case FieldType::I8:
    case FieldType::Char: return 1;
    case FieldType::U16:
    case FieldType::I16: return 2;
    case FieldType::U32:
    case FieldType::I32:
    case FieldType::F32: return 4;
    case FieldType::U64:
    case FieldType::I64:
    case FieldType::F64: return 8;
    default: return 0;
  }
}

// The type's spelling in the XML, which is what CRC_EXTRA hashes.
constexpr const char* typeName(FieldType t) {
  switch (t) {
    case FieldType::U8: return "uint8_t";
    case FieldType::I8: return "int8_t";
    case FieldType::U16: return "uint16_t";
    case FieldType::I16: return "int16_t";
    case FieldType::U32: return "uint32_t";
    case FieldType::I32: return "int32_t";
    case FieldType::U64: return "uint64_t";
    case FieldType::I64: return "int64_t";
    case FieldType::F32: return "float";
    case FieldType::F64: return "double";
    case FieldType::Char: return "char";
    default: return "";
  }
}

// The C++ type of a field's element. char, signed char and unsigned char are distinct types, so
// char[] text fields keep their own FieldType.
template <class T>
constexpr FieldType fieldTypeOf() {
  if constexpr (std::is_same_v<T, uint8_t>) {
    return FieldType::U8;
  } else if constexpr (std::is_same_v<T, int8_t>) {
    return FieldType::I8;
  } else if constexpr (std::is_same_v<T, uint16_t>) {
    return FieldType::U16;
  } else if constexpr (std::is_same_v<T, int16_t>) {
    return FieldType::I16;
  } else if constexpr (std::is_same_v<T, uint32_t>) {
    return FieldType::U32;
  } else if constexpr (std::is_same_v<T, int32_t>) {
    return FieldType::I32;
  } else if constexpr (std::is_same_v<T, uint64_t>) {
    return FieldType::U64;
  } else if constexpr (std::is_same_v<T, int64_t>) {
    return FieldType::I64;
  } else if constexpr (std::is_same_v<T, float>) {
    return FieldType::F32;
  } else if constexpr (std::is_same_v<T, double>) {
    return FieldType::F64;
  } else {
    static_assert(std::is_same_v<T, char>, "not a MAVLink field type");
    return FieldType::Char;
  }
}

// ---- X.25 CRC (CRC-16/MCRF4XX), as MAVLink uses it ----------------------------------------------
constexpr uint16_t kCrcInit = 0xFFFF;

constexpr uint16_t crcAccumulate(uint8_t byte, uint16_t crc) {
  uint8_t t = static_cast<uint8_t>(byte ^ static_cast<uint8_t>(crc & 0xFF));
  t = static_cast<uint8_t>(t ^ static_cast<uint8_t>(t << 4));
  return static_cast<uint16_t>((crc >> 8) ^ (static_cast<uint16_t>(t) << 8) ^
                               (static_cast<uint16_t>(t) << 3) ^ (t >> 4));
}

constexpr uint16_t crcAccumulate(const char* text, uint16_t crc) {
  for (; *text != '\0'; ++text) {
    crc = crcAccumulate(static_cast<uint8_t>(*text), crc);
  }
  return crc;
}

constexpr uint16_t crcAccumulate(const uint8_t* data, size_t n, uint16_t crc) {
  for (size_t i = 0; i < n; ++i) {
    crc = crcAccumulate(data[i], crc);
  }
  return crc;
}

// ---- layout -------------------------------------------------------------------------------------
template <size_t N>
struct Layout {
  std::array<uint16_t, N> offset{};     // payload offset of field i (XML order)
  std::array<uint8_t, N> wire_order{};  // wire_order[k]: XML index of the k-th field on the wire
  uint16_t length{0};                   // full payload, extensions included
  uint16_t base_length{0};              // without extensions (MAVLink 1's length)
  uint8_t crc_extra{0};
};

template <size_t N>
constexpr Layout<N> computeLayout(const char* message_name, const FieldDef (&fields)[N]) {
  Layout<N> l{};
  size_t k = 0;
  uint16_t offset = 0;
  uint16_t crc = crcAccumulate(message_name, kCrcInit);
  crc = crcAccumulate(' ', crc);
  constexpr uint8_t kSizes[] = {8, 4, 2, 1};
  for (const uint8_t size : kSizes) {
    for (size_t i = 0; i < N; ++i) {
      const FieldDef& f = fields[i];
      if (f.extension || typeSize(f.type) != size) {
        continue;
      }
      l.wire_order[k++] = static_cast<uint8_t>(i);
      l.offset[i] = offset;
      offset = static_cast<uint16_t>(offset + size * f.count);
      crc = crcAccumulate(typeName(f.type), crc);
      crc = crcAccumulate(' ', crc);
      crc = crcAccumulate(f.name, crc);
      crc = crcAccumulate(' ', crc);
      if (f.count > 1) {
        crc = crcAccumulate(f.count, crc);
      }
    }
  }
  l.base_length = offset;
  for (size_t i = 0; i < N; ++i) {
    const FieldDef& f = fields[i];
    if (f.extension) {
      l.wire_order[k++] = static_cast<uint8_t>(i);
      l.offset[i] = offset;
      offset = static_cast<uint16_t>(offset + typeSize(f.type) * f.count);
    }
  }
  l.length = offset;
  l.crc_extra = static_cast<uint8_t>((crc & 0xFF) ^ (crc >> 8));
  return l;
}

// Whether the fields follow the XML rules the layout relies on: extensions after every base field,
// a payload of at most 255 bytes, arrays of at least one element.
template <size_t N>
constexpr bool wellFormed(const FieldDef (&fields)[N]) {
  bool in_extensions = false;
  size_t length = 0;
  for (size_t i = 0; i < N; ++i) {
    if (fields[i].extension) {
      in_extensions = true;
    } else if (in_extensions) {
      return false;
    }
    if (fields[i].count == 0 || typeSize(fields[i].type) == 0) {
      return false;
    }
    length += static_cast<size_t>(typeSize(fields[i].type)) * fields[i].count;
  }
  return length > 0 && length <= 255;
}

}  // namespace fullact::mavlink
