// The attainable thrust of an airframe at zero torque, computed exactly by linear programming from
// the effectiveness and the rotor limits (float LPs, docs/allocation.md). Not for the control loop
// in one go: the loop reads the resulting LateralThrustLimit table, which LateralLimitBuilder fills
// a bounded number of grid cells per call. All values normalized.
#pragma once

#include <cstdint>

#include "fullact/control_allocation/Effectiveness.hpp"
#include "fullact/control_allocation/detail/LexicographicSimplex.hpp"
#include "fullact/lateral_limit/LateralThrustLimit.hpp"

namespace fullact {

// Largest lateral thrust along `direction` (rad, body x-y plane, from +x toward +y) with normal
// thrust `normal` (along -z_B) and zero torque. Returns 0 when no lateral thrust in that direction
// is attainable at that normal thrust (including when the normal thrust itself is not attainable).
float attainableLateralThrust(const Effectiveness& eff, float direction, float normal);

// Largest thrust along -z_B with zero torque and zero lateral thrust (0 if none).
float attainableNormalThrust(const Effectiveness& eff);

// The lateral thrust table of an effectiveness, a few grid cells (one small LP each) per step(), so
// a board can rebuild it in flight (a rotor failure) or on the ground (a CA_* change) without
// stalling its rate loop. Each direction's cells are solved in order of normal thrust, each LP
// starting from the previous cell's commands. The builder writes into the target's stored table
// (LateralThrustLimit::setEntry); the target keeps the limit it had (the caller sets a conservative
// one) until the caller switches it to the stored table (useTable) once step() returns true.
class LateralLimitBuilder {
 public:
  static constexpr int kCells = LateralThrustLimit::kDirections * LateralThrustLimit::kNormalLevels;

  // Starts a new table (any build in progress is dropped). An underactuated effectiveness has an
  // all-zero table, filled without LPs.
  void start() { next_ = 0; }
  // Solves up to `cells` cells of the table of `eff` into `out`'s stored table; true once every
  // cell is there. `eff` must not change during one build (start() again when it does).
  bool step(const Effectiveness& eff, LateralThrustLimit& out, int cells);
  bool done() const { return next_ >= kCells; }
  int remaining() const { return done() ? 0 : kCells - next_; }

 private:
  using Lp = LexicographicSimplex<float, 5, kMaxRotors, 2>;
  int next_{kCells};
  float start_[kMaxRotors]{};  // the previous cell's commands (warm start)
  Lp lp_{};  // (warm-started: neighbouring cells share most of their optimal basis)
};

// Fills `out` with attainableLateralThrust on its direction x normal-thrust grid, in one go
// (start-up). Refuses an invalid effectiveness; an underactuated airframe gets an all-zero table.
Result computeLateralThrustLimit(const Effectiveness& eff, LateralThrustLimit& out);

}  // namespace fullact
