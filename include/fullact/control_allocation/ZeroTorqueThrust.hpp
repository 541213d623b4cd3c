// The thrust a rotor airframe can give at zero torque when it cannot give it along -z_B: after a
// rotor failure the remaining rotors may push with zero torque only along a body axis tilted away
// from -z_B (docs/control.md, "Rotor failures"). One small LP; for a mask change, not per update.
#pragma once

#include "fullact/control_allocation/Effectiveness.hpp"

namespace fullact {

// The body thrust (normalized, FRD) with zero torque whose component along -z_B is largest, the
// lateral thrust left free. Zero when no thrust at all is attainable with zero torque (the rotor
// minimums forbid it, or the effectiveness is invalid). `u` (optional) receives the commands.
Vec3 zeroTorqueThrust(const Effectiveness& eff, Effectiveness::RotorVector* u = nullptr);

}  // namespace fullact
