#include "fullact/control_allocation/Effectiveness.hpp"

#include <Eigen/Eigenvalues>

namespace fullact {

namespace {

// B^T (B B^T)^+ from the eigen-decomposition of the 6 x 6 Gram matrix; the same decomposition gives
// the rank. Fixed sizes: no heap.
int computePseudoInverse(const Effectiveness::Matrix& norm, Effectiveness::PseudoInverse& pinv) {
  const Eigen::Matrix<float, 6, 6> gram = norm * norm.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<float, 6, 6>> es(gram);
  const Eigen::Matrix<float, 6, 1> lambda = es.eigenvalues();
  const float lmax = lambda.maxCoeff();
  Eigen::Matrix<float, 6, 1> inv = Eigen::Matrix<float, 6, 1>::Zero();
  int rank = 0;
  for (int k = 0; k < 6; ++k) {
    if (lambda(k) > 1e-6f * lmax && lambda(k) > 1e-10f) {
      inv(k) = 1.f / lambda(k);
      ++rank;
    }
  }
  pinv = norm.transpose() * (es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose());
  return rank;
}

// The physical effectiveness of the rotors not in `failed` (the failed ones' columns are zero).
Effectiveness::Matrix physicalColumns(const AirframeGeometry& g, uint32_t failed) {
  Effectiveness::Matrix phys = Effectiveness::Matrix::Zero();
  for (int i = 0; i < g.count; ++i) {
    if (((failed >> i) & 1u) != 0u) {
      continue;
    }
    const RotorGeometry& r = g.rotors[i];
    const Vec3 force = r.ct * r.axis.normalized();
    phys.block<3, 1>(0, i) = r.position.cross(force) - r.km * force;
    phys.block<3, 1>(3, i) = force;
  }
  return phys;
}

}  // namespace

Effectiveness::Matrix Effectiveness::physicalMatrix() const {
  return count_ > 0 ? physicalColumns(geometry_, failed_) : Matrix::Zero();
}

Result Effectiveness::setGeometry(const AirframeGeometry& g) {
  const Result v = validateGeometry(g);
  if (!v) {
    return v;
  }
  float f_max = 0.f;
  float arm_sum = 0.f;
  for (int i = 0; i < g.count; ++i) {
    const RotorGeometry& r = g.rotors[i];
    const float fz = r.ct * r.axis.normalized().z();
    // Largest contribution along -z_B: a reversible rotor can push either way.
    f_max += r.bidirectional ? std::fabs(fz) : (fz < 0.f ? -fz : 0.f);
    arm_sum += std::hypot(r.position.x(), r.position.y());
  }
  if (!(f_max > 1e-6f)) {
    return Result::failure("no rotor can push along -z_B: normalized thrust undefined");
  }
  float arm = arm_sum / static_cast<float>(g.count);
  if (arm < 1e-3f) {
    arm = 1.f;
  }
  geometry_ = g;
  count_ = g.count;
  f_max_ = f_max;
  arm_ = arm;
  failed_ = ~0u;  // (forces the computation below)
  return setFailedRotors(0);
}

Result Effectiveness::setFailedRotors(uint32_t mask, float failed_min) {
  if (count_ == 0) {
    return Result::failure("effectiveness has no valid geometry");
  }
  if (count_ < 32 && (mask >> count_) != 0u) {
    return Result::failure("failed-rotor mask names a rotor that is not configured");
  }
  if (!(failed_min >= 0.f)) {
    return Result::failure("failed-rotor minimum must be >= 0");
  }
  if (mask == failed_ && failed_min == failed_min_) {
    return Result::success();
  }
  // (Nothing can fail from here on: computed in place, no copies on the stack.)
  normalized_ = physicalColumns(geometry_, mask);
  u_min_.setZero();
  u_max_.setZero();
  for (int i = 0; i < count_; ++i) {
    if (((mask >> i) & 1u) != 0u) {
      continue;  // failed: zero column, range [0, 0]
    }
    const RotorGeometry& r = geometry_.rotors[i];
    u_min_(i) = r.bidirectional ? -1.f : (mask != 0u ? std::fmin(r.u_min, failed_min) : r.u_min);
    u_max_(i) = 1.f;
  }
  normalized_.topRows<3>() /= f_max_ * arm_;
  normalized_.bottomRows<3>() /= f_max_;
  rank_ = computePseudoInverse(normalized_, pinv_);
  failed_ = mask;
  failed_min_ = failed_min;
  return Result::success();
}

const char* Effectiveness::actuationMessage() const {
  if (count_ == 0) {
    return "no airframe geometry";
  }
  if (rank_ == 6) {
    return "";
  }
  return "airframe is underactuated (effectiveness rank < 6): only the full-tilt attitude strategy "
         "applies";
}

// (Both in the rate loop's path: the sums are kept in registers, and no rotor vector is zeroed
// first, which the Cortex-M4F build does by a memset call; the products and their order are those
// of the column and row expressions.)
Effectiveness::Wrench Effectiveness::wrenchOf(const RotorVector& u) const {
  float w[6] = {0.f, 0.f, 0.f, 0.f, 0.f, 0.f};
  for (int j = 0; j < count_; ++j) {
    const float* b = normalized_.col(j).data();
    const float uj = u(j);
    for (int r = 0; r < 6; ++r) {
      w[r] += b[r] * uj;
    }
  }
  return Wrench(Eigen::Map<const Wrench>(w));
}

Effectiveness::RotorVector Effectiveness::pseudoInverseTimes(const Wrench& w) const {
  const Wrench v = w;  // (a local copy: loaded once, not once per row)
  RotorVector u;
  for (int j = 0; j < kMaxRotors; ++j) {
    u(j) = j < count_ ? pinv_.row(j).dot(v.transpose()) : 0.f;
  }
  return u;
}

}  // namespace fullact
