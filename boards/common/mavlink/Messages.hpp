// The messages of messages.inc as C++ structs (fields named as in the XML, arrays as std::array),
// with their field tables, compile-time layouts, payload packing and the registry the parser looks
// ids up in. Everything here is generated from messages.inc by expanding it once per purpose.
//
// Firmware-safe: no heap, no exceptions, no I/O.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "MavlinkLayout.hpp"

namespace fullact::mavlink {

template <class T, size_t N>
using FieldStorage = std::conditional_t<N == 1, T, std::array<T, N>>;

// ---- the structs --------------------------------------------------------------------------------
#define FULLACT_MAVLINK_MESSAGE(S, NAME, ID) \
  struct S {                                 \
    static constexpr uint32_t kId = ID;      \
    static constexpr const char* kName = #NAME;
#define FULLACT_MAVLINK_FIELD(S, T, name, n) FieldStorage<T, n> name{};
#define FULLACT_MAVLINK_EXTENSION(S, T, name, n) FieldStorage<T, n> name{};
#define FULLACT_MAVLINK_END(S) \
  }                            \
  ;
#include "messages.inc"
#undef FULLACT_MAVLINK_MESSAGE
#undef FULLACT_MAVLINK_FIELD
#undef FULLACT_MAVLINK_EXTENSION
#undef FULLACT_MAVLINK_END

// ---- field tables -------------------------------------------------------------------------------
namespace fields {
#define FULLACT_MAVLINK_MESSAGE(S, NAME, ID) inline constexpr FieldDef k##S[] = {
#define FULLACT_MAVLINK_FIELD(S, T, name, n) {#name, fieldTypeOf<T>(), n, false},
#define FULLACT_MAVLINK_EXTENSION(S, T, name, n) {#name, fieldTypeOf<T>(), n, true},
#define FULLACT_MAVLINK_END(S) \
  }                            \
  ;                            \
  static_assert(wellFormed(k##S), "malformed MAVLink message: " #S);
#include "messages.inc"
#undef FULLACT_MAVLINK_MESSAGE
#undef FULLACT_MAVLINK_FIELD
#undef FULLACT_MAVLINK_EXTENSION
#undef FULLACT_MAVLINK_END
}  // namespace fields

// ---- layouts ------------------------------------------------------------------------------------
template <class M>
struct MessageTraits;

#define FULLACT_MAVLINK_MESSAGE(S, NAME, ID)                                           \
  template <>                                                                          \
  struct MessageTraits<S> {                                                            \
    static constexpr const FieldDef* kFields = fields::k##S;                           \
    static constexpr size_t kFieldCount = sizeof(fields::k##S) / sizeof(FieldDef);     \
    static constexpr Layout<kFieldCount> kLayout = computeLayout(#NAME, fields::k##S); \
  };
#define FULLACT_MAVLINK_FIELD(S, T, name, n)
#define FULLACT_MAVLINK_EXTENSION(S, T, name, n)
#define FULLACT_MAVLINK_END(S)
#include "messages.inc"
#undef FULLACT_MAVLINK_MESSAGE
#undef FULLACT_MAVLINK_FIELD
#undef FULLACT_MAVLINK_EXTENSION
#undef FULLACT_MAVLINK_END

// ---- little-endian field access -----------------------------------------------------------------
namespace wire {

template <class T>
void put(uint8_t* p, T v) {
  static_assert(std::is_arithmetic_v<T>, "scalar field");
  using U = std::conditional_t<
      sizeof(T) == 1, uint8_t,
      std::conditional_t<sizeof(T) == 2, uint16_t,
                         std::conditional_t<sizeof(T) == 4, uint32_t, uint64_t>>>;
  U u = 0;
  std::memcpy(&u, &v, sizeof(T));
  for (size_t i = 0; i < sizeof(T); ++i) {
    p[i] = static_cast<uint8_t>(u >> (8 * i));
  }
}

template <class T, size_t N>
void put(uint8_t* p, const std::array<T, N>& v) {
  for (size_t i = 0; i < N; ++i) {
    put(p + i * sizeof(T), v[i]);
  }
}

template <class T>
void get(const uint8_t* p, T& v) {
  static_assert(std::is_arithmetic_v<T>, "scalar field");
  using U = std::conditional_t<
      sizeof(T) == 1, uint8_t,
      std::conditional_t<sizeof(T) == 2, uint16_t,
                         std::conditional_t<sizeof(T) == 4, uint32_t, uint64_t>>>;
  U u = 0;
  for (size_t i = 0; i < sizeof(T); ++i) {
    u = static_cast<U>(u | static_cast<U>(static_cast<U>(p[i]) << (8 * i)));
  }
  std::memcpy(&v, &u, sizeof(T));
}

template <class T, size_t N>
void get(const uint8_t* p, std::array<T, N>& v) {
  for (size_t i = 0; i < N; ++i) {
    get(p + i * sizeof(T), v[i]);
  }
}

}  // namespace wire

// ---- payload packing ----------------------------------------------------------------------------
// packPayload writes the full payload (MessageTraits<M>::kLayout.length bytes); unpackPayload reads
// it from a buffer at least that long (the parser zero-fills truncated payloads to that length).
#define FULLACT_MAVLINK_MESSAGE(S, NAME, ID)            \
  inline void packPayload(const S& m, uint8_t* p) {     \
    const auto& off = MessageTraits<S>::kLayout.offset; \
    size_t i = 0;
#define FULLACT_MAVLINK_FIELD(S, T, name, n) wire::put(p + off[i++], m.name);
#define FULLACT_MAVLINK_EXTENSION(S, T, name, n) wire::put(p + off[i++], m.name);
#define FULLACT_MAVLINK_END(S) \
  (void)i;                     \
  }
#include "messages.inc"
#undef FULLACT_MAVLINK_MESSAGE
#undef FULLACT_MAVLINK_FIELD
#undef FULLACT_MAVLINK_EXTENSION
#undef FULLACT_MAVLINK_END

#define FULLACT_MAVLINK_MESSAGE(S, NAME, ID)            \
  inline void unpackPayload(const uint8_t* p, S& m) {   \
    const auto& off = MessageTraits<S>::kLayout.offset; \
    size_t i = 0;
#define FULLACT_MAVLINK_FIELD(S, T, name, n) wire::get(p + off[i++], m.name);
#define FULLACT_MAVLINK_EXTENSION(S, T, name, n) wire::get(p + off[i++], m.name);
#define FULLACT_MAVLINK_END(S) \
  (void)i;                     \
  }
#include "messages.inc"
#undef FULLACT_MAVLINK_MESSAGE
#undef FULLACT_MAVLINK_FIELD
#undef FULLACT_MAVLINK_EXTENSION
#undef FULLACT_MAVLINK_END

// ---- registry -----------------------------------------------------------------------------------
struct MessageInfo {
  uint32_t id;
  const char* name;
  uint8_t crc_extra;
  uint16_t length;       // full payload
  uint16_t base_length;  // without extensions
  const FieldDef* fields;
  const uint16_t* offsets;  // per field, XML order
  size_t field_count;
};

#define FULLACT_MAVLINK_MESSAGE(S, NAME, ID) \
  {S::kId,                                   \
   S::kName,                                 \
   MessageTraits<S>::kLayout.crc_extra,      \
   MessageTraits<S>::kLayout.length,         \
   MessageTraits<S>::kLayout.base_length,    \
   MessageTraits<S>::kFields,                \
   MessageTraits<S>::kLayout.offset.data(),  \
   MessageTraits<S>::kFieldCount},
#define FULLACT_MAVLINK_FIELD(S, T, name, n)
#define FULLACT_MAVLINK_EXTENSION(S, T, name, n)
#define FULLACT_MAVLINK_END(S)
inline constexpr MessageInfo kMessages[] = {
#include "messages.inc"
};
#undef FULLACT_MAVLINK_MESSAGE
#undef FULLACT_MAVLINK_FIELD
#undef FULLACT_MAVLINK_EXTENSION
#undef FULLACT_MAVLINK_END

inline constexpr size_t kMessageCount = sizeof(kMessages) / sizeof(kMessages[0]);

// The message with `id`, or nullptr for one this table does not know.
constexpr const MessageInfo* findMessage(uint32_t id) {
  for (const MessageInfo& m : kMessages) {
    if (m.id == id) {
      return &m;
    }
  }
  return nullptr;
}

constexpr bool idsUnique() {
  for (size_t i = 0; i < kMessageCount; ++i) {
    for (size_t j = i + 1; j < kMessageCount; ++j) {
      if (kMessages[i].id == kMessages[j].id) {
        return false;
      }
    }
  }
  return true;
}
static_assert(idsUnique(), "a message id appears twice in messages.inc");

}  // namespace fullact::mavlink
