#include "fullact/control_allocation/ControlAllocator.hpp"

#include "LexicographicSimplexImpl.hpp"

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

Result ControlAllocation::setEffectiveness(const Effectiveness& effectiveness) {
  if (!effectiveness.valid()) {
    return Result::failure("effectiveness has no valid geometry");
  }
  eff_ = &effectiveness;
  configureLp();
  return Result::success();
}

ControlAllocator::ControlAllocator(const ControlAllocator& other)
    : ControlAllocation(other), own_(other.own_) {
  if (bound()) {
    rebind(&own_);
  }
}

ControlAllocator& ControlAllocator::operator=(const ControlAllocator& other) {
  if (this != &other) {
    ControlAllocation::operator=(other);
    own_ = other.own_;
    if (bound()) {
      rebind(&own_);
    }
  }
  return *this;
}

Result ControlAllocator::setEffectiveness(const Effectiveness& effectiveness) {
  if (!effectiveness.valid()) {
    return Result::failure("effectiveness has no valid geometry");
  }
  own_ = effectiveness;
  return ControlAllocation::setEffectiveness(own_);
}

Result ControlAllocator::setFailedRotors(uint32_t mask) {
  const Result r = own_.setFailedRotors(mask);
  if (r && bound()) {
    configureLp();
  }
  return r;
}

void ControlAllocation::setPriority(AllocationPriority priority) {
  priority_ = priority;
  configureLp();
}

// The prioritised problem as one lexicographic LP. Structural variables: u (n commands in their
// box) and sigma_k (n + k) in [0, |d_k|], the achieved length of level k along its demand d_k
// (scale s_k = sigma_k / |d_k|). Level k's rows are written in an orthonormal frame whose first
// axis is d_k / |d_k| (a Householder reflection of the level's rows): "along" row  a^T B_k u =
// sigma_k, and "across" rows  c^T B_k u = 0. The scale variable then has a single unit entry and
// every row has O(1) coefficients, whatever the ratio of the demand's components (a row such as
// B_pitch u = s d_pitch with a tiny d_pitch would force tiny pivots, which float cannot afford).
// Objectives, in order, for each level k:
//   2k     minimize the L1 elastic error of level k's (rotated) rows: 0 whenever the segment
//          {s d_k, s in [0, 1]} meets what is still attainable, which keeps the direction of the
//          level's demand. Only when not even s = 0 can be met (e.g. an idle-thrust floor) does it
//          fall back to the nearest point (in that frame's L1 sense);
//   2k+1   maximize sigma_k.
// The LP keeps every earlier objective at its optimum, so higher levels are never degraded.
void ControlAllocation::configureLp() {
  if (eff_ == nullptr) {
    return;  // (set by setEffectiveness)
  }
  const Effectiveness& eff = *eff_;
  const int n = eff.rotorCount();
  const int prio = static_cast<int>(priority_);
  const int levels = kLevelCount[prio];
  lp_.reset(6, n + levels, 2 * levels);
  // The coefficients depend on the demand's direction and are set by allocatePrioritized.
  for (int r = 0; r < 6; ++r) {
    lp_.setWeight(2 * kLevels[prio][r], r, 1.f);
  }
  for (int j = 0; j < n; ++j) {
    lp_.setBounds(j, eff.uMin()(j), eff.uMax()(j));
  }
  for (int k = 0; k < levels; ++k) {
    lp_.setCost(2 * k + 1, n + k, -1.f);
  }
}

const char* toString(AllocationStatus s) {
  static constexpr const char* kNames[] = {"ok", "iteration_limit", "solver_failed"};
  static_assert(
      sizeof(kNames) / sizeof(kNames[0]) == static_cast<int>(AllocationStatus::SolverFailed) + 1,
      "one name per status");
  return enumName(kNames, static_cast<int>(s));
}

Result ControlAllocatorParams::validate() const {
  const int m = static_cast<int>(method);
  const int p = static_cast<int>(priority);
  if (m < 0 || m > 2) {
    return Result::failure("CA_METHOD out of range [0, 2]");
  }
  if (p < 0 || p > 3) {
    return Result::failure("CA_PRIO out of range [0, 3]");
  }
  return Result::success();
}

Result ControlAllocation::setPivotLimit(int pivots) {
  if (pivots < 1 || pivots > kMaxPivots) {
    return Result::failure("allocation pivot limit out of range [1, 64]");
  }
  pivot_limit_ = pivots;
  return Result::success();
}

Result ControlAllocation::setParams(const ControlAllocatorParams& params) {
  const Result r = params.validate();
  if (!r) {
    return r;
  }
  method_ = params.method;
  if (params.priority != priority_) {
    setPriority(params.priority);
  }
  return Result::success();
}

int ControlAllocation::levelOf(int axis) const {
  return kLevels[static_cast<int>(priority_)][axis];
}
int ControlAllocation::levelCount() const { return kLevelCount[static_cast<int>(priority_)]; }

bool ControlAllocation::inBounds(const Rotors& u, float tol) const {
  for (int i = 0; i < eff_->rotorCount(); ++i) {
    if (u(i) < eff_->uMin()(i) - tol || u(i) > eff_->uMax()(i) + tol) {
      return false;
    }
  }
  return true;
}

ControlAllocation::Rotors ControlAllocation::allocatePseudoInverseClip(const Wrench& d) const {
  const Rotors u = eff_->pseudoInverseTimes(d);
  return u.cwiseMax(eff_->uMin()).cwiseMin(eff_->uMax());
}

ControlAllocation::Rotors ControlAllocation::allocateSequentialDesaturation(const Wrench& d) const {
  const int n = eff_->rotorCount();
  const auto& P = eff_->pseudoInverse();
  const Rotors& lo = eff_->uMin();
  const Rotors& hi = eff_->uMax();

  // Gain k such that u + k v brings the saturated rotors back inside [lo, upper] (sum of the most
  // negative and the most positive needed gain, so saturations on both sides partly cancel).
  // An entry below the pseudo-inverse's round-off (relative to its largest entry) is an exact 0
  // computed in float: dividing by it would follow the round-off (a fused multiply-add makes such a
  // 0 come out as 3.8e-7 on a Cortex-M4F, where x86 without FMA gets 0).
  const float tiny = kPseudoInverseRoundOff * P.cwiseAbs().maxCoeff();
  auto gain = [&](const Rotors& v, const Rotors& u, const Rotors& upper) {
    float k_min = 0.f;
    float k_max = 0.f;
    for (int i = 0; i < n; ++i) {
      if (std::fabs(v(i)) <= tiny) {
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

ControlAllocation::Rotors ControlAllocation::allocatePrioritized(const Wrench& d, int& iterations,
                                                                 AllocationStatus& status,
                                                                 Wrench& achieved,
                                                                 bool& have_achieved) {
  const int n = eff_->rotorCount();
  const auto& B = eff_->matrix();
  const Rotors& lo = eff_->uMin();
  const Rotors& hi = eff_->uMax();
  const Rotors u_pinv = eff_->pseudoInverseTimes(d);
  iterations = 0;
  if (inBounds(u_pinv, 0.f)) {
    achieved = eff_->wrenchOf(u_pinv);  // (the output's wrench too: computed once)
    if ((achieved - d).cwiseAbs().maxCoeff() < 1e-6f) {
      have_achieved = true;
      return u_pinv;
    }
  }

  const int prio = static_cast<int>(priority_);
  const int levels = kLevelCount[prio];
  for (int k = 0; k < levels; ++k) {
    int rows[6];
    int m = 0;
    float g = 0.f;
    for (int r = 0; r < 6; ++r) {
      if (kLevels[prio][r] == k) {
        rows[m++] = r;
        g += d(r) * d(r);
      }
    }
    g = std::sqrt(g);
    // Householder H = I - 2 v v^T / v^T v with v = dh + sign(dh_0) e_0 maps dh = d_k / |d_k| to
    // -sign(dh_0) e_0; the rows of H B_k are the along row (first) and the across rows, and
    // H B_k u = H (s d_k) = -sign(dh_0) sigma e_0.
    if (m == 1) {
      // (H = -1, exactly what the general form below computes for one row.)
      const int r = rows[0];
      const float flip = g > 0.f ? -1.f : 1.f;
      for (int j = 0; j < n; ++j) {
        lp_.setCoefficient(r, j, flip * B(r, j));
      }
      lp_.setCoefficient(r, n + k, g > 0.f ? (d(r) >= 0.f ? 1.f : -1.f) : 0.f);
    } else {
      float v[6] = {};               // (fixed size: a few stores)
      for (int i = 0; i < m; ++i) {  // (0 without demand)
        v[i] = g > 0.f ? d(rows[i]) / g : 0.f;
      }
      float vv = 1.f;
      float along_sign = 1.f;
      if (g > 0.f) {
        along_sign = v[0] >= 0.f ? 1.f : -1.f;
        v[0] += along_sign;
        vv = 0.f;
        for (int i = 0; i < m; ++i) {
          vv += v[i] * v[i];
        }
      }
      const float h = 2.f / vv;
      float hv[6];
      for (int i = 0; i < m; ++i) {
        hv[i] = h * v[i];
      }
      for (int j = 0; j < n; ++j) {
        const float* const col = &B(0, j);
        float vb = 0.f;  // v^T (column j of B_k)
        for (int i = 0; i < m; ++i) {
          vb += v[i] * col[rows[i]];
        }
        for (int i = 0; i < m; ++i) {
          lp_.setCoefficient(rows[i], j, col[rows[i]] - hv[i] * vb);
        }
      }
      for (int i = 0; i < m; ++i) {
        lp_.setCoefficient(rows[i], n + k, (i == 0 && g > 0.f) ? along_sign : 0.f);
      }
    }
    // A level without demand is held at zero (sigma fixed at 0, meaningless there).
    lp_.setBounds(n + k, 0.f, g);
    lp_.setStart(n + k, g);
  }
  for (int j = 0; j < n; ++j) {
    // Warm start at the clipped pseudo-inverse with every scale at 1: usually a few pivots from the
    // optimum.
    lp_.setStart(j, u_pinv(j));
  }
  using Lp = decltype(lp_);
  const Lp::Status solved = lp_.solve(pivot_limit_);
  iterations = lp_.iterations();
  if (solved == Lp::Status::IterationLimit) {
    status = AllocationStatus::IterationLimit;  // the iterate is within the box: still usable
  } else if (solved != Lp::Status::Optimal) {
    status = AllocationStatus::SolverFailed;
    return allocatePseudoInverseClip(d);
  }
  Rotors u_lp = Rotors::Zero();
  for (int j = 0; j < n; ++j) {
    u_lp(j) = lp_.x(j);
  }

  // The simplex ends on a vertex (many rotors at a limit). Among the commands that produce the same
  // wrench, move along the segment toward the pseudo-inverse of that wrench as far as the box
  // allows: smoother commands, identical achieved wrench.
  const Rotors u_ref = eff_->pseudoInverseTimes(eff_->wrenchOf(u_lp));
  float t = 0.f;
  for (int j = 0; j < n; ++j) {
    const float span = u_lp(j) - u_ref(j);
    if (u_ref(j) < lo(j) && span > 0.f) {
      t = fmaxOf(t, (lo(j) - u_ref(j)) / span);
    } else if (u_ref(j) > hi(j) && span < 0.f) {
      t = fmaxOf(t, (hi(j) - u_ref(j)) / span);
    }
  }
  t = t > 1.f ? 1.f : t;
  const Rotors u = u_ref + t * (u_lp - u_ref);
  return u.cwiseMax(lo).cwiseMin(hi);
}

AllocationOutput ControlAllocation::allocate(const Vec3& torque_sp, const Vec3& thrust_sp) {
  AllocationOutput out;
  if (eff_ == nullptr || !eff_->valid()) {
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
  Wrench achieved;
  bool have_achieved = false;
  switch (method_) {
    case AllocationMethod::PseudoInverseClip: u = allocatePseudoInverseClip(d); break;
    case AllocationMethod::SequentialDesaturation: u = allocateSequentialDesaturation(d); break;
    case AllocationMethod::Prioritized:
    default: u = allocatePrioritized(d, out.iterations, out.status, achieved, have_achieved); break;
  }
  const int n = eff_->rotorCount();
  if (!have_achieved) {
    achieved = eff_->wrenchOf(u);
  }
  out.count = n;
  // Every method's commands past the rotor count are 0 (the pseudo-inverse's rows there are 0, and
  // the box there is [0, 0]).
  Eigen::Map<Rotors>(out.u.data()) = u;
  out.torque_achieved = achieved.head<3>();
  out.thrust_achieved = achieved.tail<3>();
  // What is not achieved, and in which direction each axis is saturated (one pass: this runs in
  // every rate-loop step).
  bool saturated = false;
  for (int r = 0; r < 6; ++r) {
    const float e = d(r) - achieved(r);
    (r < 3 ? out.unallocated_torque(r) : out.unallocated_thrust(r - 3)) = e;
    const bool positive = e > kSaturationTolerance;
    const bool negative = e < -kSaturationTolerance;
    out.saturation_positive[static_cast<size_t>(r)] = positive;
    out.saturation_negative[static_cast<size_t>(r)] = negative;
    saturated = saturated || positive || negative;  // |e| > tolerance
  }
  out.saturated = saturated;
  return out;
}

}  // namespace fullact
