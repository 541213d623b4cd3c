// fullact_eval core: one JSON object in, one JSON object out (see docs/eval.md).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace fullact::eval {

// Steady-state Attitude + Thrust Setpoint Generator evaluation of one request object into `out`;
// false with `why` naming the key on bad input.
[[nodiscard]] bool evalSetpoint(const nlohmann::json& request, nlohmann::json& out,
                                std::string& why);

// One input line to one output line: dispatches on "op", and answers every error (malformed JSON,
// bad key or value) with {"error": "..."}.
std::string evalLine(const std::string& line);

}  // namespace fullact::eval
