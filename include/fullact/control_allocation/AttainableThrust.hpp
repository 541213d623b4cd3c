// The attainable thrust of an airframe at zero torque, computed exactly by linear programming from
// the effectiveness and the rotor limits. Start-up code (a few thousand small LPs in double), not
// for the control loop; the loop reads the resulting LateralThrustLimit table. All values
// normalized.
#pragma once

#include "fullact/control_allocation/Effectiveness.hpp"
#include "fullact/lateral_limit/LateralThrustLimit.hpp"

namespace fullact {

// Largest lateral thrust along `direction` (rad, body x-y plane, from +x toward +y) with normal
// thrust `normal` (along -z_B) and zero torque. Returns 0 when no lateral thrust in that direction
// is attainable at that normal thrust (including when the normal thrust itself is not attainable).
float attainableLateralThrust(const Effectiveness& eff, float direction, float normal);

// Largest thrust along -z_B with zero torque and zero lateral thrust (0 if none).
float attainableNormalThrust(const Effectiveness& eff);

// Fills `out` with attainableLateralThrust on its direction x normal-thrust grid. Refuses an
// invalid effectiveness; an underactuated airframe gets an all-zero table.
Result computeLateralThrustLimit(const Effectiveness& eff, LateralThrustLimit& out);

}  // namespace fullact
