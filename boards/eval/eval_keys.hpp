// The keys of a fullact_eval request line, read the one way every operation reads them: a line
// holds only the keys its operation knows, each at most once (checked when parsing), numbers
// finite and within the range docs/eval.md gives for them, every refusal naming the key.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace fullact::eval {

// "\"key\"" as messages quote it.
std::string quoted(const char* key);

// `line` is an object whose keys are all in `known`; false naming the first other one.
[[nodiscard]] bool onlyKnownKeys(const nlohmann::json& line, const std::vector<const char*>& known,
                                 std::string& why);

// The number `key`, finite and within [lo, hi]; `fallback` when absent and `optional`.
[[nodiscard]] bool number(const nlohmann::json& line, const char* key, bool optional,
                          double fallback, double lo, double hi, double& out, std::string& why);

// The array `key` of `out.size()` finite numbers, each within [lo, hi] (required).
[[nodiscard]] bool numbers(const nlohmann::json& line, const char* key, double lo, double hi,
                           std::vector<double>& out, std::string& why);

}  // namespace fullact::eval
