// fullact_mavlink_layout: every message of the codec's registry as one JSON document (id, name,
// CRC_EXTRA, lengths, each field's type, array length and offset), for cross-checks against an
// independent MAVLink implementation.
#include <cstdio>

#include "Messages.hpp"

using namespace fullact::mavlink;

int main() {
  std::printf("[\n");
  for (size_t m = 0; m < kMessageCount; ++m) {
    const MessageInfo& info = kMessages[m];
    std::printf(
        "  {\"id\": %u, \"name\": \"%s\", \"crc_extra\": %u, \"length\": %u, "
        "\"base_length\": %u, \"fields\": [",
        static_cast<unsigned>(info.id), info.name, static_cast<unsigned>(info.crc_extra),
        static_cast<unsigned>(info.length), static_cast<unsigned>(info.base_length));
    for (size_t f = 0; f < info.field_count; ++f) {
      const FieldDef& d = info.fields[f];
      std::printf(
          "%s{\"name\": \"%s\", \"type\": \"%s\", \"count\": %u, \"offset\": %u, "
          "\"extension\": %s}",
          f == 0 ? "" : ", ", d.name, typeName(d.type), static_cast<unsigned>(d.count),
          static_cast<unsigned>(info.offsets[f]), d.extension ? "true" : "false");
    }
    std::printf("]}%s\n", m + 1 < kMessageCount ? "," : "");
  }
  std::printf("]\n");
  return 0;
}
