// Fuzz harness: the scenario loader, with the parameter checks fullact_sitl uses. Invariants: no
// exception leaves it; a refusal names the file and says why, in bounded printable ASCII, and
// leaves the scenario it was given unchanged; an accepted scenario has a valid run name.
#include <string>

#include "ParameterLayers.hpp"
#include "fuzz_check.hpp"
#include "scenario/Scenario.hpp"

using namespace fullact::sitl;

namespace {

bool printableAscii(const std::string& s) {
  for (const char c : s) {
    if (c < 0x20 || c > 0x7e) {
      return false;
    }
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const ScenarioLoadOptions options = scenarioLoadOptions(FULLACT_SOURCE_DIR);
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string label = "fuzz.yaml";
  Scenario out;
  out.name = "untouched";
  std::string error;
  bool ok = false;
  FUZZ_NO_THROW(ok = parseScenario(text, label, FULLACT_SOURCE_DIR "/boards/sitl/scenarios", out,
                                   error, options));
  if (ok) {
    FUZZ_CHECK(validRunName(out.name), out.name);
    return 0;
  }
  FUZZ_CHECK(error.rfind(label, 0) == 0 && error.size() > label.size() + 2, error);
  FUZZ_CHECK(error.size() <= 4096, error);
  FUZZ_CHECK(printableAscii(error), error);
  FUZZ_CHECK(out.name == "untouched", "a refused load changed the scenario");
  return 0;
}
