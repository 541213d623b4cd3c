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
#include <cstdint>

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

  // The entries are stored as 16-bit multiples of a per-table step (half the RAM of float): the
  // step is the smallest power of two that holds every entry written (setTable: that table's
  // largest; setEntry: it only grows, and the entries already stored are rounded to the larger
  // step). A stored entry is within half a step of the value written, or within one step if the
  // step grew after it was written. The paper hexarotor's table (entries below 0.5) has a step of
  // 2^-17, 7.6e-6 of normalized thrust.
  float entry(int direction, int level) const;  // the stored value (0 outside the table)
  float resolution() const { return step_; }

  bool isTable() const { return is_table_; }
  float constant() const { return constant_; }

  // Limit for a lateral thrust pointing at `direction` (rad, body frame) with normal thrust
  // `normal` (>= 0 means upward along -z_B). Bilinear interpolation, periodic in direction, clamped
  // in normal.
  float maxLateral(float direction, float normal) const;

  // The same, with the direction taken from a body-frame lateral vector (x, y). A zero vector gets
  // the smallest limit over all directions at that normal thrust, the conservative choice.
  float maxLateral(const Vec2& lateral, float normal) const;

  // A direction located on the grid once, for look-ups at several normal thrusts in it (what the
  // generators do while a limit settles): maxLateral(locate(v), n) == maxLateral(v, n).
  struct Direction {
    enum class Kind : uint8_t { Grid, MinOverDirections, Invalid };
    int i0{0};
    int i1{0};
    float weight{0.f};  // of i1
    Kind kind{Kind::Invalid};
  };
  Direction locate(const Vec2& lateral) const;
  float maxLateral(const Direction& direction, float normal) const;

  // Smallest limit over all directions at the given normal thrust (the table's per-level minimum,
  // interpolated: never above the true minimum of the interpolated table).
  float minOverDirections(float normal) const;

  // Whether a body thrust (normalized, FRD) is within the limit: its lateral part no longer than
  // the limit in its direction at its normal part. A thrust that points down is never within it.
  bool admits(const Vec3& thrust_body, float rel_tol = 1e-5f) const;
  // The same, with the limit at that thrust already looked up.
  static bool admitsWith(const Vec3& thrust_body, float limit, float rel_tol = 1e-5f);

  // The largest tilt (rad) of the thrust axis from the vertical at which the airframe still holds
  // `thrust` (normalized, straight up) when the lateral thrust it needs points along
  // `body_direction` (rad, body x-y plane): the tilt where thrust sin(tilt) meets the limit at
  // thrust cos(tilt), found by bisection. Start-up and reporting work, not for the control loop.
  float holdableTilt(float body_direction, float thrust) const;

 private:
  static constexpr uint32_t kCodeMax = 0xFFFFu;
  static constexpr float kFirstStep = 1.f / 1048576.f;  // 2^-20: entries up to 0.0625
  Direction locateAngle(float direction) const;
  float interpolateNormal(int dir_index, float normal_index) const;  // in steps
  void growStep(float value);  // the step doubled until `value` fits, the stored entries rounded

  bool is_table_{false};
  float constant_{0.f};
  float step_{kFirstStep};
  std::array<std::array<uint16_t, kNormalLevels>, kDirections> codes_{};
  std::array<float, kNormalLevels> min_by_level_{};
};

}  // namespace fullact
