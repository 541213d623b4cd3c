#include "fullact/control_allocation/ControlAllocator.hpp"

namespace fullact {

namespace {

// Levels per axis (roll, pitch, yaw, x, y, z) for each AllocationPriority.
constexpr int kLevels[4][6] = {
    {0, 0, 1, 3, 3, 2},
    {0, 0, 2, 3, 3, 1},
    {0, 0, 0, 2, 2, 1},
    {0, 0, 0, 1, 1, 1},
};
constexpr int kLevelCount[4] = {4, 4, 3, 2};

}  // namespace

Result ControlAllocator::setEffectiveness(const Effectiveness& effectiveness) {
  if (!effectiveness.valid()) {
    return Result::failure("effectiveness has no valid geometry");
  }
  eff_ = effectiveness;
  configureLp();
  return Result::success();
}

void ControlAllocator::setPriority(AllocationPriority priority) {
  priority_ = priority;
  configureLp();
}

// The prioritised problem as one lexicographic LP. Structural variables: u (n commands in their box)
// and s_k (n + k), the scale of level k. Row r (level k):  B_r u - d_r s_k (+ elastic) = 0.
// Objectives, in order, for each level k:
//   2k     minimize the L1 elastic error of level k's rows: 0 whenever the segment {s d_k, s in [0, 1]}
//          meets what is still attainable, which keeps the direction of the level's demand (a
//          positive multiple of it). Only when not even s = 0 can be met (e.g. an idle-thrust floor)
//          does it fall back to the point of least L1 distance from that segment;
//   2k+1   maximize s_k.
// The LP keeps every earlier objective at its optimum, so higher levels are never degraded.
void ControlAllocator::configureLp() {
  const int n = eff_.rotorCount();
  const int prio = static_cast<int>(priority_);
  const int levels = kLevelCount[prio];
  lp_.reset(6, n + levels, 2 * levels);
  for (int r = 0; r < 6; ++r) {
    for (int j = 0; j < n; ++j) {
      lp_.setCoefficient(r, j, eff_.matrix()(r, j));
    }
    lp_.setWeight(2 * kLevels[prio][r], r, 1.f);
  }
  for (int j = 0; j < n; ++j) {
    lp_.setBounds(j, eff_.uMin()(j), eff_.uMax()(j));
  }
  for (int k = 0; k < levels; ++k) {
    lp_.setCost(2 * k + 1, n + k, -1.f);
  }
}

Result ControlAllocator::setMethod(int32_t ca_method) {
  if (ca_method < 0 || ca_method > 2) {
    return Result::failure("CA_METHOD out of range [0, 2]");
  }
  method_ = static_cast<AllocationMethod>(ca_method);
  return Result::success();
}

Result ControlAllocator::setPriority(int32_t ca_prio) {
  if (ca_prio < 0 || ca_prio > 3) {
    return Result::failure("CA_PRIO out of range [0, 3]");
  }
  setPriority(static_cast<AllocationPriority>(ca_prio));
  return Result::success();
}

int ControlAllocator::levelOf(int axis) const {
  return kLevels[static_cast<int>(priority_)][axis];
}
int ControlAllocator::levelCount() const { return kLevelCount[static_cast<int>(priority_)]; }

bool ControlAllocator::inBounds(const Rotors& u, float tol) const {
  for (int i = 0; i < eff_.rotorCount(); ++i) {
    if (u(i) < eff_.uMin()(i) - tol || u(i) > eff_.uMax()(i) + tol) {
      return false;
    }
  }
  return true;
}

ControlAllocator::Rotors ControlAllocator::allocatePseudoInverseClip(const Wrench& d) const {
  const Rotors u = eff_.pseudoInverse() * d;
  return u.cwiseMax(eff_.uMin()).cwiseMin(eff_.uMax());
}

ControlAllocator::Rotors ControlAllocator::allocateSequentialDesaturation(const Wrench& d) const {
  const int n = eff_.rotorCount();
  const auto& P = eff_.pseudoInverse();
  const Rotors& lo = eff_.uMin();
  const Rotors& hi = eff_.uMax();

  // Gain k such that u + k v brings the saturated rotors back inside [lo, upper] (sum of the most
  // negative and the most positive needed gain, so saturations on both sides partly cancel).
  auto gain = [&](const Rotors& v, const Rotors& u, const Rotors& upper) {
    float k_min = 0.f;
    float k_max = 0.f;
    for (int i = 0; i < n; ++i) {
      if (std::fabs(v(i)) < 1e-7f) {
        continue;
      }
      float k = 0.f;
      if (u(i) < lo(i)) {
        k = (lo(i) - u(i)) / v(i);
      } else if (u(i) > upper(i)) {
        k = (upper(i) - u(i)) / v(i);
      } else {
        continue;
      }
      k_min = k < k_min ? k : k_min;
      k_max = k > k_max ? k : k_max;
    }
    return k_min + k_max;
  };
  // A full step, then half of what is still needed (handles asymmetric saturation).
  auto desaturate = [&](Rotors& u, const Rotors& v, const Rotors& upper, bool reduce_thrust_only) {
    const float k = gain(v, u, upper);
    if (reduce_thrust_only && k < 0.f) {
      return;
    }
    u += k * v;
    u += 0.5f * gain(v, u, upper) * v;
  };

  Wrench no_yaw = d;
  no_yaw(kYaw) = 0.f;
  Rotors u = P * no_yaw;
  const Rotors v_z = P.col(kThrustZ);
  // Thrust along -z_B: the pseudo-inverse column of row z is mostly negative, so a positive gain
  // lowers the collective thrust; the first pass may only lower it (PX4: airmode disabled).
  desaturate(u, v_z, hi, true);
  desaturate(u, P.col(kRoll), hi, false);
  desaturate(u, P.col(kPitch), hi, false);
  const Rotors v_yaw = P.col(kYaw);
  u += d(kYaw) * v_yaw;
  // Yaw may use 15 % headroom above the maximum, which the final thrust reduction takes back.
  const Rotors hi_yaw = hi + 0.15f * (hi - lo);
  desaturate(u, v_yaw, hi_yaw, false);
  desaturate(u, v_z, hi, true);
  return u.cwiseMax(lo).cwiseMin(hi);
}

ControlAllocator::Rotors ControlAllocator::allocatePrioritized(const Wrench& d, int& iterations) {
  const int n = eff_.rotorCount();
  const auto& B = eff_.matrix();
  const auto& P = eff_.pseudoInverse();
  const Rotors& lo = eff_.uMin();
  const Rotors& hi = eff_.uMax();
  const Rotors u_pinv = P * d;
  iterations = 0;
  if (inBounds(u_pinv, 0.f) && (B * u_pinv - d).cwiseAbs().maxCoeff() < 1e-6f) {
    return u_pinv;
  }

  const int prio = static_cast<int>(priority_);
  const int levels = kLevelCount[prio];
  bool demanded[kMaxLevels] = {};
  for (int r = 0; r < 6; ++r) {
    const int k = kLevels[prio][r];
    lp_.setCoefficient(r, n + k, -d(r));
    demanded[k] = demanded[k] || d(r) != 0.f;
  }
  for (int k = 0; k < levels; ++k) {
    // A level without demand is held at zero; its scale is then meaningless and fixed.
    lp_.setBounds(n + k, 0.f, demanded[k] ? 1.f : 0.f);
    lp_.setStart(n + k, 1.f);
  }
  for (int j = 0; j < n; ++j) {
    // Warm start at the clipped pseudo-inverse with every scale at 1: usually a few pivots from the
    // optimum.
    lp_.setStart(j, u_pinv(j));
  }
  lp_.solve(kMaxPivots);
  iterations = lp_.iterations();
  Rotors u_lp = Rotors::Zero();
  for (int j = 0; j < n; ++j) {
    u_lp(j) = lp_.x(j);
  }

  // The simplex ends on a vertex (many rotors at a limit). Among the commands that produce the same
  // wrench, move along the segment toward the pseudo-inverse of that wrench as far as the box allows:
  // smoother commands, identical achieved wrench.
  const Rotors u_ref = P * (B * u_lp);
  float t = 0.f;
  for (int j = 0; j < n; ++j) {
    const float span = u_lp(j) - u_ref(j);
    if (u_ref(j) < lo(j) && span > 0.f) {
      t = std::fmax(t, (lo(j) - u_ref(j)) / span);
    } else if (u_ref(j) > hi(j) && span < 0.f) {
      t = std::fmax(t, (hi(j) - u_ref(j)) / span);
    }
  }
  t = t > 1.f ? 1.f : t;
  const Rotors u = u_ref + t * (u_lp - u_ref);
  return u.cwiseMax(lo).cwiseMin(hi);
}

AllocationOutput ControlAllocator::allocate(const Vec3& torque_sp, const Vec3& thrust_sp) {
  AllocationOutput out;
  if (!eff_.valid()) {
    return out;
  }
  Wrench d;
  d.head<3>() = torque_sp;
  d.tail<3>() = thrust_sp;
  for (int r = 0; r < 6; ++r) {
    if (!std::isfinite(d(r))) {
      d(r) = 0.f;
    }
  }
  Rotors u;
  switch (method_) {
    case AllocationMethod::PseudoInverseClip:
      u = allocatePseudoInverseClip(d);
      break;
    case AllocationMethod::SequentialDesaturation:
      u = allocateSequentialDesaturation(d);
      break;
    case AllocationMethod::Prioritized:
    default:
      u = allocatePrioritized(d, out.iterations);
      break;
  }
  const int n = eff_.rotorCount();
  for (int i = n; i < kMaxRotors; ++i) {
    u(i) = 0.f;
  }
  const Wrench achieved = eff_.matrix() * u;
  out.count = n;
  for (int i = 0; i < kMaxRotors; ++i) {
    out.u[static_cast<size_t>(i)] = u(i);
  }
  out.torque_achieved = achieved.head<3>();
  out.thrust_achieved = achieved.tail<3>();
  out.unallocated_torque = d.head<3>() - out.torque_achieved;
  out.unallocated_thrust = d.tail<3>() - out.thrust_achieved;
  for (int r = 0; r < 6; ++r) {
    const float e = d(r) - achieved(r);
    out.saturation_positive[static_cast<size_t>(r)] = e > kSaturationTolerance;
    out.saturation_negative[static_cast<size_t>(r)] = e < -kSaturationTolerance;
    out.saturated = out.saturated || std::fabs(e) > kSaturationTolerance;
  }
  return out;
}

}  // namespace fullact
