#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "fullact_sim/Environment.hpp"

namespace fullact::sim {

// ---- random numbers
// -------------------------------------------------------------------------------

double GaussianRng::uniformOpen() {
  // 53 random bits mapped to the midpoints of 2^53 equal cells: strictly inside (0, 1).
  return (static_cast<double>(engine_() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

double GaussianRng::next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double radius = std::sqrt(-2.0 * std::log(uniformOpen()));
  const double angle = 2.0 * kPi * uniformOpen();
  spare_ = radius * std::sin(angle);
  has_spare_ = true;
  return radius * std::cos(angle);
}

uint64_t deriveSeed(uint64_t seed, uint64_t stream) {
  uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// ---- Dryden turbulence
// ------------------------------------------------------------------------------

DrydenTurbulence DrydenTurbulence::lowAltitude(double height, double wind20) {
  const double h_m = std::clamp(height, 3.0, 300.0);
  const double h_ft = h_m / 0.3048;
  const double k = 0.177 + 0.000823 * h_ft;
  DrydenTurbulence d;
  const double sigma_w = 0.1 * std::fabs(wind20);
  const double sigma_uv = sigma_w / std::pow(k, 0.4);
  const double l_uv = h_ft / std::pow(k, 1.2) * 0.3048;
  d.sigma = Vec3d(sigma_uv, sigma_uv, sigma_w);
  d.length = Vec3d(l_uv, l_uv, h_m);
  return d;
}

namespace {

using Mat4 = Eigen::Matrix4d;

// Matrix exponential by scaling and squaring with a Taylor series (only used at construction).
Mat4 expm(const Mat4& m) {
  const double norm = m.cwiseAbs().rowwise().sum().maxCoeff();
  int squarings = 0;
  double scale = 1.0;
  while (norm * scale > 0.25) {
    scale *= 0.5;
    ++squarings;
  }
  const Mat4 a = m * scale;
  Mat4 result = Mat4::Identity();
  Mat4 term = Mat4::Identity();
  for (int k = 1; k <= 18; ++k) {
    term = term * a / static_cast<double>(k);
    result += term;
  }
  for (int i = 0; i < squarings; ++i) {
    result = result * result;
  }
  return result;
}

}  // namespace

Wind::Wind(const WindDesc& desc, double dt, uint64_t seed) : desc_(desc), rng_(seed) {
  const DrydenTurbulence& t = desc_.turbulence;
  turbulent_ = t.sigma.allFinite() && (t.sigma.array() > 0.0).any();
  const Vec3d steady_h(desc_.steady.x(), desc_.steady.y(), 0.0);
  if (steady_h.norm() > 1e-9) {
    const double chi = std::atan2(steady_h.y(), steady_h.x());
    wind_to_ned_ << std::cos(chi), -std::sin(chi), 0.0, std::sin(chi), std::cos(chi), 0.0, 0.0, 0.0,
        1.0;
  }
  if (turbulent_) {
    const double speed = t.airspeed > 0.0 ? t.airspeed : std::max(desc_.steady.norm(), 1.0);
    const double sigma_u = std::max(t.sigma.x(), 0.0);
    const double tu = t.length.x() / speed;
    u_a_ = std::exp(-dt / tu);
    u_b_ = sigma_u * std::sqrt(1.0 - u_a_ * u_a_);
    u_state_ = sigma_u * rng_.next();  // start in the stationary distribution

    auto build = [&](double sigma, double length, Filter2* f) {
      // Companion form of K (1 + sqrt(3) T s) / (1 + T s)^2 with K = sigma sqrt(T): unit-intensity
      // white noise enters x2'; the output variance is K^2 / T = sigma^2.
      const double tc = length / speed;
      const double gain = std::max(sigma, 0.0) * std::sqrt(tc);
      Eigen::Matrix2d a;
      a << 0.0, 1.0, -1.0 / (tc * tc), -2.0 / tc;
      f->c << gain / (tc * tc), gain * std::sqrt(3.0) / tc;
      // Van Loan: exp([[-A, G G^T], [0, A^T]] dt) gives the discrete transition and noise
      // covariance.
      Mat4 m = Mat4::Zero();
      m.topLeftCorner<2, 2>() = -a * dt;
      m(1, 3) = dt;  // G G^T = diag(0, 1)
      m.bottomRightCorner<2, 2>() = a.transpose() * dt;
      const Mat4 e = expm(m);
      f->a = e.bottomRightCorner<2, 2>().transpose();
      Eigen::Matrix2d qd = f->a * e.topRightCorner<2, 2>();
      qd = 0.5 * (qd + qd.transpose());
      f->l = Eigen::LLT<Eigen::Matrix2d>(qd).matrixL();
      // Stationary covariance: A P + P A^T + G G^T = 0 solved as a linear system in vec(P).
      Eigen::Matrix4d kron;
      const Eigen::Matrix2d id = Eigen::Matrix2d::Identity();
      for (int i = 0; i < 2; ++i) {
        for (int j = 0; j < 2; ++j) {
          kron.block<2, 2>(2 * i, 2 * j) = id(i, j) * a + a(i, j) * id;
        }
      }
      const Eigen::Vector4d rhs(0.0, 0.0, 0.0, -1.0);
      const Eigen::Vector4d p = kron.fullPivLu().solve(rhs);
      Eigen::Matrix2d pm;
      pm << p(0), p(2), p(1), p(3);
      pm = 0.5 * (pm + pm.transpose());
      const Eigen::Matrix2d pl = Eigen::LLT<Eigen::Matrix2d>(pm).matrixL();
      const double n0 = rng_.next();
      const double n1 = rng_.next();
      f->x = pl * Eigen::Vector2d(n0, n1);
    };
    build(t.sigma.y(), t.length.y(), &v_);
    build(t.sigma.z(), t.length.z(), &w_);
  }
  refreshBase();
}

void Wind::refreshBase() {
  if (turbulent_) {
    turbulence_ = wind_to_ned_ * Vec3d(u_state_, v_.c * v_.x, w_.c * w_.x);
  }
  base_ = desc_.steady + turbulence_;
}

void Wind::step() {
  if (!turbulent_) {
    return;
  }
  const double nu = rng_.next();
  const double nv0 = rng_.next();
  const double nv1 = rng_.next();
  const double nw0 = rng_.next();
  const double nw1 = rng_.next();
  u_state_ = u_a_ * u_state_ + u_b_ * nu;
  v_.x = v_.a * v_.x + v_.l * Eigen::Vector2d(nv0, nv1);
  w_.x = w_.a * w_.x + w_.l * Eigen::Vector2d(nw0, nw1);
  refreshBase();
}

Vec3d Wind::gustVelocity(const Gust& gust, double t) {
  if (!(gust.duration > 0.0) || t < gust.start || t > gust.start + gust.duration) {
    return Vec3d::Zero();
  }
  const double phase = 2.0 * kPi * (t - gust.start) / gust.duration;
  return gust.peak * (0.5 * (1.0 - std::cos(phase)));
}

Vec3d Wind::gusts(double t) const {
  Vec3d sum = Vec3d::Zero();
  for (const Gust& g : desc_.gusts) {
    sum += gustVelocity(g, t);
  }
  return sum;
}

}  // namespace fullact::sim
