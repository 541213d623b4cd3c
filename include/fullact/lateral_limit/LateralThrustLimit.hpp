// The maximum lateral thrust F_lmax that the setpoint generators respect.
//
// The paper takes F_lmax as a constant (FA_LAT_MAX > 0 keeps that). The real attainable lateral
// thrust of a tilted-rotor airframe depends on the direction in the body x-y plane and on the
// normal thrust (the attainable set is a polytope, PX4 issue #22746). The allocation module
// computes it once at start-up from the geometry (an exact LP per grid point) and stores it here as
// a table; the control loop only interpolates. All quantities are normalized thrust (1 = maximum
// collective thrust).
#pragma once

#include <array>

#include "fullact/common/math.hpp"

namespace fullact {

class LateralThrustLimit {
 public:
  static constexpr int kDirections = 72;    // 5 deg steps over the full circle
  static constexpr int kNormalLevels = 21;  // normal thrust 0 .. kNormalMax
  static constexpr float kNormalMax = 1.f;

  LateralThrustLimit() { (void)setConstant(0.f); }  // (0 is always accepted)

  // The paper's constant limit, the same in every direction and at every normal thrust.
  Result setConstant(float lat_max);

  // Table mode. table[i][j]: limit at direction i * 360/kDirections deg (body frame, from +x toward
  // +y) and normal thrust j * kNormalMax / (kNormalLevels - 1). Values must be finite and >= 0.
  using Table = std::array<std::array<float, kNormalLevels>, kDirections>;
  Result setTable(const Table& table);

  // The table built in place, one entry at a time, without a second copy of it (firmware RAM): the
  // limit in force stays what it was (usually a conservative constant) while entries are written,
  // and useTable() switches to the stored table once every entry is there. setConstant() keeps the
  // stored entries, so useTable() can go back to them.
  Result setEntry(int direction, int level, float value);  // finite and >= 0
  void useTable();

  bool isTable() const { return is_table_; }
  float constant() const { return constant_; }
  const Table& table() const { return table_; }

  // Limit for a lateral thrust pointing at `direction` (rad, body frame) with normal thrust
  // `normal`
  // (>= 0 means upward along -z_B). Bilinear interpolation, periodic in direction, clamped in
  // normal.
  float maxLateral(float direction, float normal) const;

  // The same, with the direction taken from a body-frame lateral vector (x, y). A zero vector gets
  // the smallest limit over all directions at that normal thrust, the conservative choice.
  float maxLateral(const Vec2& lateral, float normal) const;

  // Smallest limit over all directions at the given normal thrust (the table's per-level minimum,
  // interpolated: never above the true minimum of the interpolated table).
  float minOverDirections(float normal) const;

  // Whether a body thrust (normalized, FRD) is within the limit: its lateral part no longer than
  // the limit in its direction at its normal part. A thrust that points down is never within it.
  bool admits(const Vec3& thrust_body, float rel_tol = 1e-5f) const;

  // The largest tilt (rad) of the thrust axis from the vertical at which the airframe still holds
  // `thrust` (normalized, straight up) when the lateral thrust it needs points along
  // `body_direction` (rad, body x-y plane): the tilt where thrust sin(tilt) meets the limit at
  // thrust cos(tilt), found by bisection. Start-up and reporting work, not for the control loop.
  float holdableTilt(float body_direction, float thrust) const;

 private:
  float interpolateNormal(int dir_index, float normal_index) const;

  bool is_table_{false};
  float constant_{0.f};
  Table table_{};
  std::array<float, kNormalLevels> min_by_level_{};
};

}  // namespace fullact
