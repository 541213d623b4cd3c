// fullact_eval operations on the control allocation (docs/allocation.md, "fullact_eval"):
//   {"op": "allocate", "airframe": "<file>", "force_N": [x,y,z], "moment_Nm": [x,y,z],
//    "method": "prioritized" | "pinv_clip" | "sequential_desaturation"}        (method optional)
//     -> {"u": [...], "force_N": [...], "moment_Nm": [...], "saturated": b}     (achieved, body FRD)
//   {"op": "lateral_limit", "airframe": "<file>", "normal_force_N": f, "direction": rad}
//     -> {"lateral_max_N": v}
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "fullact/control_allocation/AirframeGeometry.hpp"
#include "fullact/parameters/Parameters.hpp"

namespace fullact::eval {

// The parameters of an airframe file (QGroundControl .params, read by boards/common), all or nothing.
// Throws std::invalid_argument with the loader's "path:line: problem" message.
ParameterStore readAirframeParams(const std::string& path);

// The airframe geometry of a .params file (CA_* parameters), validated. Throws std::invalid_argument.
AirframeGeometry readAirframeFile(const std::string& path);

// True for the "op" values handled here.
bool isAllocationOp(const std::string& op);

// Evaluates one "allocate" or "lateral_limit" line. Throws std::invalid_argument with a message
// naming the key on bad input.
nlohmann::json evalAllocationOp(const nlohmann::json& line);

}  // namespace fullact::eval
