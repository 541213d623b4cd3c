// writeParamsText: a translation unit of its own, so a firmware that only loads parameter text does
// not link snprintf's float formatting (which takes heap memory in newlib).
#include <cstdio>

#include "fullact/parameters/Parameters.hpp"

namespace fullact {

Result writeParamsText(const ParameterStore& store, char* buf, size_t cap, size_t* needed,
                       const ParamWriteOptions& options) {
  size_t total = 0;
  auto emit = [&](const char* fmt, auto... args) {
    char* dst = (buf != nullptr && total < cap) ? buf + total : nullptr;
    const size_t room = (dst != nullptr) ? cap - total : 0;
    const int n = std::snprintf(dst, room, fmt, args...);
    if (n > 0) {
      total += static_cast<size_t>(n);
    }
  };
  emit(
      "# Onboard parameters for Vehicle %u\n#\n# Stack: FullAct\n#\n"
      "# Vehicle-Id Component-Id Name Value Type\n",
      static_cast<unsigned>(options.vehicle_id));
  for (size_t i = 0; i < kParamCount; ++i) {
    const ParamId id = static_cast<ParamId>(i);
    if (options.only_changed && store.isDefault(id)) {
      continue;
    }
    const ParamMeta& m = kParamMeta[i];
    if (m.type == ParamType::INT32) {
      emit("%u\t%u\t%s\t%ld\t%d\n", static_cast<unsigned>(options.vehicle_id),
           static_cast<unsigned>(options.component_id), m.name, static_cast<long>(store.getInt(id)),
           kMavParamTypeInt32);
    } else {
      // %.9g round-trips every float exactly.
      emit("%u\t%u\t%s\t%.9g\t%d\n", static_cast<unsigned>(options.vehicle_id),
           static_cast<unsigned>(options.component_id), m.name,
           static_cast<double>(store.getFloat(id)), kMavParamTypeReal32);
    }
  }
  if (needed != nullptr) {
    *needed = total;
  }
  if (buf != nullptr && cap > 0 && total >= cap) {
    buf[cap - 1] = '\0';
  }
  if (total + 1 > cap) {
    return Result::failure("buffer too small for the parameter file");
  }
  return Result::success();
}

}  // namespace fullact
