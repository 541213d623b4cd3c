// fullact_eval operations on the control allocation (docs/allocation.md, "fullact_eval"):
//   {"op": "allocate", "airframe": "<file>", "force_N": [x,y,z], "moment_Nm": [x,y,z],
//    "method": "prioritized" | "pinv_clip" | "sequential_desaturation"}        (method optional)
//     -> {"u": [...], "force_N": [...], "moment_Nm": [...], "saturated": b}     (achieved, body
//     FRD)
//   {"op": "lateral_limit", "airframe": "<file>", "normal_force_N": f, "direction": rad}
//     -> {"lateral_max_N": v}
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "fullact/control_allocation/AirframeGeometry.hpp"
#include "fullact/parameters/Parameters.hpp"

namespace fullact::eval {

// The parameters of an airframe file (QGroundControl .params, read by boards/common), all or
// nothing; false with the loader's "path:line: problem" message.
[[nodiscard]] bool readAirframeParams(const std::string& path, ParameterStore& out,
                                      std::string& why);

// The airframe geometry of a .params file (CA_* parameters), validated; false with the problem.
[[nodiscard]] bool readAirframeFile(const std::string& path, AirframeGeometry& out,
                                    std::string& why);

// True for the "op" values handled here.
bool isAllocationOp(const std::string& op);

// Evaluates one "allocate" or "lateral_limit" line into `out`; false with `why` naming the key on
// bad input.
[[nodiscard]] bool evalAllocationOp(const nlohmann::json& line, nlohmann::json& out,
                                    std::string& why);

}  // namespace fullact::eval
