// Shared types and small maths helpers for the FullAct modules.
// Conventions (docs/design.md, "Conventions"): NED inertial frame, FRD body frame, Hamilton
// quaternions (w, x, y, z) rotating body vectors into NED. Library code is float and heap-free.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "fullact/common/Result.hpp"

namespace fullact {

using Vec2 = Eigen::Matrix<float, 2, 1>;
using Vec3 = Eigen::Matrix<float, 3, 1>;
using Mat3 = Eigen::Matrix<float, 3, 3>;
using Quat = Eigen::Quaternion<float>;

constexpr float kPi = 3.14159265358979323846f;
constexpr float kGravity = 9.80665f;  // m/s^2, standard gravity as PX4 CONSTANTS_ONE_G

constexpr float deg2rad(float deg) { return deg * (kPi / 180.f); }
constexpr float rad2deg(float rad) { return rad * (180.f / kPi); }

// PX4's "not controlled" marker in setpoints, and the value of an unknown estimate.
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

inline bool isFinite(float v) { return std::isfinite(v); }
// What a parameter that must be a positive amount is checked with (NaN and infinity refused).
inline bool positiveFinite(float v) { return v > 0.f && std::isfinite(v); }
// What a parameter that may be zero is checked with; a vector (gains) on every component.
inline bool nonNegativeFinite(float v) { return v >= 0.f && std::isfinite(v); }
inline bool nonNegativeFinite(const Vec3& v) { return v.allFinite() && (v.array() >= 0.f).all(); }
// A vector of kNaN: no axis controlled, or nothing known.
inline Vec3 nanVec3() { return Vec3::Constant(kNaN); }

// std::fmax and std::fmin, inline: the same answers (a NaN argument gives the other one), without
// the library call that newlib makes of them on the Cortex-M4F (about 30 instructions, most of them
// classifying both arguments), which the control loops pay several times per step.
inline float fmaxOf(float a, float b) { return (a > b || b != b) ? a : b; }
inline float fminOf(float a, float b) { return (a < b || b != b) ? a : b; }
template <typename Derived>
inline bool isFinite(const Eigen::MatrixBase<Derived>& m) {
  return m.allFinite();
}
inline bool isFinite(const Quat& q) { return q.coeffs().allFinite(); }

// atan2 from a polynomial on [0, 1] (odd, degree 11, least-squares fitted against the largest
// error) and the octant symmetries: within 2e-6 rad, a fraction of the library call's cost in the
// loops that need several per update (the lateral table's look-up, the feasibility guard).
// atan2(0, 0) is 0; a NaN argument gives NaN.
inline float atan2Poly(float y, float x) {
  const float ax = std::fabs(x);
  const float ay = std::fabs(y);
  const float hi = ax > ay ? ax : ay;
  const float lo = ax > ay ? ay : ax;
  if (!(hi > 0.f)) {
    return hi == 0.f ? 0.f : kNaN;
  }
  const float a = lo / hi;
  const float s = a * a;
  float r =
      a *
      (0.999977219f +
       s * (-0.332622828f +
            s * (0.193540374f + s * (-0.116426474f + s * (0.0526473421f + s * -0.0117191318f)))));
  if (ay > ax) {
    r = 0.5f * kPi - r;
  }
  if (x < 0.f) {
    r = kPi - r;
  }
  return y < 0.f ? -r : r;
}

// Sine and cosine of an angle within [-pi/2, pi/2] from their Taylor series (to the 11th and 12th
// power): within 2.1e-7 there, without the library's range reduction. Half angles of rotations
// within [0, pi] are the use.
inline void sinCosSmall(float a, float* s, float* c) {
  const float x2 = a * a;
  *s = a * (1.f +
            x2 * (-1.f / 6.f +
                  x2 * (1.f / 120.f +
                        x2 * (-1.f / 5040.f + x2 * (1.f / 362880.f + x2 * (-1.f / 39916800.f))))));
  *c = 1.f + x2 * (-0.5f + x2 * (1.f / 24.f +
                                 x2 * (-1.f / 720.f +
                                       x2 * (1.f / 40320.f +
                                             x2 * (-1.f / 3628800.f + x2 * (1.f / 479001600.f))))));
}

// Angle wrapped into [-pi, pi).
inline float wrapPi(float a) {
  if (!std::isfinite(a)) {
    return a;
  }
  a = std::fmod(a + kPi, 2.f * kPi);
  if (a < 0.f) {
    a += 2.f * kPi;
  }
  return a - kPi;
}

// The name of enumerator `value` from a table listing every enumerator in order (the library's
// toString functions, which then need no switch); "unknown" outside the table.
template <std::size_t N>
constexpr const char* enumName(const char* const (&names)[N], int value) {
  return value >= 0 && static_cast<std::size_t>(value) < N ? names[value] : "unknown";
}

// The largest s in [0, s_max] with |b + s d| <= r, or -1 when even s = 0 is outside (|b| > r).
inline float largestScaleWithin(const Vec2& b, const Vec2& d, float r, float s_max) {
  const float c = b.squaredNorm() - r * r;
  if (c > 0.f) {
    return -1.f;
  }
  const float a = d.squaredNorm();
  if (a < 1e-12f) {
    return s_max;
  }
  // |b + s d|^2 = r^2 has roots of opposite sign (c <= 0): the positive one bounds s.
  const float half_b = b.dot(d);
  const float s = (-half_b + std::sqrt(half_b * half_b - a * c)) / a;
  return s < s_max ? s : s_max;
}

inline float clampf(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }

// Yaw rotation about the down axis.
inline Quat quatFromYaw(float yaw) { return Quat(Eigen::AngleAxisf(yaw, Vec3::UnitZ())); }

// R = Rz(yaw) Ry(pitch) Rx(roll), the ZYX Euler convention used by PX4 (paper eq. for fixed
// attitude).
inline Quat quatFromEuler(float roll, float pitch, float yaw) {
  return Quat(Eigen::AngleAxisf(yaw, Vec3::UnitZ()) * Eigen::AngleAxisf(pitch, Vec3::UnitY()) *
              Eigen::AngleAxisf(roll, Vec3::UnitX()));
}

// ZYX Euler angles (roll, pitch, yaw) of a rotation matrix, as PX4's matrix::Eulerf, including its
// handling of the pitch = +-90 deg singularity (roll set to zero, all rotation put in yaw).
inline float eulerPitch(const Mat3& R) { return std::asin(clampf(-R(2, 0), -1.f, 1.f)); }
inline bool eulerSingular(float pitch) {
  return std::fabs(pitch - kPi / 2.f) < 1.0e-3f || std::fabs(pitch + kPi / 2.f) < 1.0e-3f;
}
inline float eulerYaw(const Mat3& R, float pitch) {
  if (std::fabs(pitch - kPi / 2.f) < 1.0e-3f) {
    return std::atan2(R(1, 2), R(0, 2));
  }
  if (std::fabs(pitch + kPi / 2.f) < 1.0e-3f) {
    return std::atan2(-R(1, 2), -R(0, 2));
  }
  return std::atan2(R(1, 0), R(0, 0));
}
inline Vec3 eulerFromRotation(const Mat3& R) {
  const float pitch = eulerPitch(R);
  const float roll = eulerSingular(pitch) ? 0.f : std::atan2(R(2, 1), R(2, 2));
  return Vec3(roll, pitch, eulerYaw(R, pitch));
}
inline Vec3 eulerFromQuat(const Quat& q) { return eulerFromRotation(q.toRotationMatrix()); }
// eulerFromQuat(q).z() without the roll (whose library call the compiler must keep: it may set
// errno), for the loops that need the heading only.
inline float yawFromQuat(const Quat& q) {
  const Mat3 R = q.toRotationMatrix();
  return eulerYaw(R, eulerPitch(R));
}

// Tilt of an attitude: the angle between its body z axis and NED down, and the direction (from
// North toward East) in which the thrust vector -z_B leans. Direction is 0 when there is no tilt.
struct Tilt {
  float angle{0.f};
  float direction{0.f};
};
inline Tilt tiltOfBodyZ(const Vec3& body_z) {
  Tilt t;
  const float hx = -body_z.x();
  const float hy = -body_z.y();
  const float h2 = hx * hx + hy * hy;
  t.angle = std::atan2(std::sqrt(h2), body_z.z());  // atan2, not acos: exact near zero tilt
  t.direction = h2 > 1e-12f ? std::atan2(hy, hx) : 0.f;
  return t;
}
inline Tilt tiltOf(const Quat& q) { return tiltOfBodyZ(q * Vec3::UnitZ()); }

// Rotation angle between two unit attitudes, in [0, pi]. atan2 of the relative rotation keeps full
// precision for small angles, where acos of a dot product near 1 loses it.
inline float angleBetween(const Quat& a, const Quat& b) {
  const Quat d = a.conjugate() * b;
  return 2.f * std::atan2(d.vec().norm(), std::fabs(d.w()));
}

// Moves `from` toward `to` by at most `max_angle` (rad) along the shortest arc. Returns `to` when
// it is within reach. Well defined for every pair of unit quaternions (no division by a vanishing
// sine).
inline Quat rotateToward(const Quat& from, const Quat& to, float max_angle) {
  Quat d = from.conjugate() * to;  // relative rotation, in the body of `from`
  if (d.w() < 0.f) {
    d.coeffs() = -d.coeffs();  // shortest arc
  }
  const float sin_half = d.vec().norm();
  const float angle = 2.f * std::atan2(sin_half, d.w());
  if (!(angle > max_angle) || sin_half < 1e-9f) {
    return to;
  }
  return (from * Quat(Eigen::AngleAxisf(max_angle, d.vec() / sin_half))).normalized();
}

}  // namespace fullact
