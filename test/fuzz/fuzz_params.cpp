// Fuzz harness: the QGroundControl .params reader, as fullact_sitl and fullact_eval load airframes.
// Invariants: no exception leaves it; a refusal says why (naming the origin) and leaves the store
// exactly as it was; an accepted file saved and loaded again gives the same store.
#include <cstring>
#include <string>

#include "fuzz_check.hpp"
#include "param_file.hpp"

using namespace fullact;

namespace {

bool sameValues(const ParameterStore& a, const ParameterStore& b) {
  for (size_t i = 0; i < kParamCount; ++i) {
    const auto id = static_cast<ParamId>(i);
    const float x = a.getFloat(id);
    const float y = b.getFloat(id);
    if (std::memcmp(&x, &y, sizeof x) != 0 || a.getInt(id) != b.getInt(id)) {
      return false;
    }
  }
  return true;
}

void check(const std::string& text, bool ignore_unknown) {
  ParameterStore store;
  const ParameterStore before = store;
  ParamLoadOptions options;
  options.ignore_unknown = ignore_unknown;
  board::ParamFileResult r;
  FUZZ_NO_THROW(r = board::loadParamString(store, text, "fuzz.params", options));
  if (!r.ok) {
    FUZZ_CHECK(r.error.rfind("fuzz.params", 0) == 0 && r.error.size() > 13, r.error);
    FUZZ_CHECK(r.error.size() <= 4096, r.error);
    FUZZ_CHECK(sameValues(store, before), "a refused load changed the store: " + r.error);
    FUZZ_CHECK(store.generation() == before.generation(), "a refused load counted a change");
    return;
  }
  FUZZ_CHECK(r.applied <= kParamCount, std::to_string(r.applied));
  std::string saved;
  FUZZ_NO_THROW(saved = board::paramsToString(store));
  ParameterStore again;
  board::ParamFileResult back;
  FUZZ_NO_THROW(back = board::loadParamString(again, saved, "saved.params"));
  FUZZ_CHECK(back.ok, back.error);
  FUZZ_CHECK(sameValues(store, again), "save then load differs");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  check(text, false);
  check(text, true);
  return 0;
}
