// Fuzz harness: fullact_eval's line handling, line by line as the tool reads its input. Invariant:
// every line that is not blank is answered by exactly one JSON object on one line, in printable
// ASCII, and an error answer says why; no exception leaves it.
#include <nlohmann/json.hpp>
#include <string>

#include "eval_setpoint.hpp"
#include "fuzz_check.hpp"

namespace {

void checkLine(const std::string& line) {
  std::string answer;
  FUZZ_NO_THROW(answer = fullact::eval::evalLine(line));
  for (const char c : answer) {
    FUZZ_CHECK(c >= 0x20 && c <= 0x7e, answer);
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(answer);
  } catch (const std::exception& e) {
    FUZZ_CHECK(false, answer + " is not JSON: " + e.what());
  }
  FUZZ_CHECK(j.is_object() && !j.empty(), answer);
  if (j.contains("error")) {
    FUZZ_CHECK(j.size() == 1 && j["error"].is_string() && !j["error"].get<std::string>().empty(),
               answer);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  size_t at = 0;
  while (at <= input.size()) {
    size_t end = input.find('\n', at);
    if (end == std::string::npos) {
      end = input.size();
    }
    const std::string line = input.substr(at, end - at);
    if (line.find_first_not_of(" \t\r") != std::string::npos) {
      checkLine(line);
    }
    at = end + 1;
  }
  return 0;
}
