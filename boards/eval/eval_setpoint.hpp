// fullact_eval core: one JSON object in, one JSON object out (see docs/eval.md).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace fullact::eval {

// Steady-state Attitude + Thrust Setpoint Generator evaluation of one request object. Throws
// std::invalid_argument with a message naming the key on bad input.
nlohmann::json evalSetpoint(const nlohmann::json& request);

// One input line to one output line: dispatches on "op", and turns every error (malformed JSON,
// bad key or value) into {"error": "..."}. Never throws.
std::string evalLine(const std::string& line);

}  // namespace fullact::eval
