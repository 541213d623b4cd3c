// Quality of the allocation methods on 10,000 random infeasible demands for the paper hexarotor,
// against the exact optimum of the prioritised problem. The problem, level by level (roll/pitch,
// then yaw, then thrust z, then lateral thrust), over commands in [u_min, 1]: achieve s times the
// level's demand with the largest s in [0, 1], without changing what the earlier levels achieved
// (so each level keeps its demand's direction); if no s can be met, the least L1 distance from the
// segment {s d, s in [0, 1]} instead. The reference solves it in double with the tests' dense
// simplex (support/dense_simplex.hpp: standard form, Bland's rule, one LP per objective with the
// earlier optima as constraints), independent of the library's bounded lexicographic simplex.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "airframe_files.hpp"
#include "fullact/control_allocation/ControlAllocator.hpp"
#include "support/dense_simplex.hpp"

using namespace fullact;

namespace {

using DenseSimplex = test::DenseSimplex<double>;

struct Reference {
  Eigen::Matrix<double, 6, 1> achieved;
  std::array<double, 4> distance{};  // per level: L1 distance from the segment {s d, s in [0, 1]}
  std::array<double, 4> scale{};     // per level: s
};

// The lexicographic max-scale optimum for demand d; level of each axis as in `level`.
Reference referenceOptimum(const Effectiveness& eff, const Eigen::Matrix<double, 6, 1>& d,
                           const int (&level)[6]) {
  const int n = eff.rotorCount();
  const Eigen::Matrix<double, 6, kMaxRotors> B = eff.matrix().cast<double>();
  // Columns: v (n, u = lo + v), sigma (4, level scales), p (6), q (6), s (n, box slack),
  // r (4, scale slack), t (8, objective slack).
  const int cv = 0;
  const int cg = n;
  const int cp = n + 4;
  const int cq = n + 10;
  const int cs = n + 16;
  const int cr = 2 * n + 16;
  const int ct = 2 * n + 20;
  const int ncols = 2 * n + 28;
  DenseSimplex lp(ncols);
  for (int i = 0; i < 6; ++i) {
    // B (lo + v) - d_i sigma - p + q = 0
    std::vector<double> a(static_cast<size_t>(ncols), 0.0);
    double r = 0.0;
    for (int j = 0; j < n; ++j) {
      a[static_cast<size_t>(cv + j)] = B(i, j);
      r -= B(i, j) * static_cast<double>(eff.uMin()(j));
    }
    a[static_cast<size_t>(cg + level[i])] = -d(i);
    a[static_cast<size_t>(cp + i)] = -1.0;
    a[static_cast<size_t>(cq + i)] = 1.0;
    lp.addRow(a, r, r >= 0 ? cq + i : cp + i);
  }
  for (int j = 0; j < n; ++j) {
    std::vector<double> a(static_cast<size_t>(ncols), 0.0);
    a[static_cast<size_t>(cv + j)] = 1.0;
    a[static_cast<size_t>(cs + j)] = 1.0;
    lp.addRow(a, static_cast<double>(eff.uMax()(j) - eff.uMin()(j)), cs + j);
  }
  for (int k = 0; k < 4; ++k) {
    std::vector<double> a(static_cast<size_t>(ncols), 0.0);
    a[static_cast<size_t>(cg + k)] = 1.0;
    a[static_cast<size_t>(cr + k)] = 1.0;
    lp.addRow(a, 1.0, cr + k);
  }
  Reference ref;
  for (int k = 0; k < 4; ++k) {
    // First the distance from the segment, then the scale, each kept (to 1e-9) afterwards.
    std::vector<double> c(static_cast<size_t>(ncols), 0.0);
    for (int i = 0; i < 6; ++i) {
      if (level[i] == k) {
        c[static_cast<size_t>(cp + i)] = 1.0;
        c[static_cast<size_t>(cq + i)] = 1.0;
      }
    }
    const double dist = lp.minimize(c);
    c[static_cast<size_t>(ct + 2 * k)] = 1.0;
    lp.addRow(c, dist + 1e-9, ct + 2 * k);
    std::vector<double> g(static_cast<size_t>(ncols), 0.0);
    g[static_cast<size_t>(cg + k)] = -1.0;
    const double neg_scale = lp.minimize(g);
    g[static_cast<size_t>(ct + 2 * k + 1)] = 1.0;
    lp.addRow(g, neg_scale + 1e-9, ct + 2 * k + 1);
    ref.distance[static_cast<size_t>(k)] = dist;
    ref.scale[static_cast<size_t>(k)] = -neg_scale;
  }
  Eigen::Matrix<double, kMaxRotors, 1> u = Eigen::Matrix<double, kMaxRotors, 1>::Zero();
  for (int j = 0; j < n; ++j) {
    u(j) = static_cast<double>(eff.uMin()(j)) + lp.value(cv + j);
  }
  ref.achieved = B * u;
  return ref;
}

// L1 error per priority class of an achieved wrench.
std::array<double, 4> classErrors(const Eigen::Matrix<double, 6, 1>& d,
                                  const Eigen::Matrix<double, 6, 1>& w, const int (&level)[6]) {
  std::array<double, 4> e{};
  for (int r = 0; r < 6; ++r) {
    e[static_cast<size_t>(level[r])] += std::fabs(d(r) - w(r));
  }
  return e;
}

// Angle [deg] between a demanded and an achieved 2-axis vector (0 if either is zero).
double angleDeg(double dx, double dy, double ax, double ay) {
  if (std::hypot(dx, dy) < 1e-12 || std::hypot(ax, ay) < 1e-12) {
    return 0.0;
  }
  return std::fabs(std::atan2(dx * ay - dy * ax, dx * ax + dy * ay)) * 57.29577951308232;
}

struct Stats {
  double sum[4]{};
  double max[4]{};
  double ang_sum{0};
  double accel_sum{0};  // |J^-1 torque error|, rad/s^2
  double accel_max{0};
  double rp_angle_max{0};  // deg, achieved vs demanded roll/pitch torque
  double rp_angle_sum{0};
  void add(const std::array<double, 4>& e) {
    for (int k = 0; k < 4; ++k) {
      sum[k] += e[static_cast<size_t>(k)];
      max[k] = std::max(max[k], e[static_cast<size_t>(k)]);
    }
    ang_sum += e[0] + e[1];
  }
};

}  // namespace

TEST(AllocationQuality, PaperHexaRandomInfeasibleDemands) {
  const Effectiveness eff = test::loadEffectiveness("paper_hexa.params");
  test::ParamMap params = test::readParams("paper_hexa.params");
  const Eigen::Vector3d inertia(params["SIH_IXX"], params["SIH_IYY"], params["SIH_IZZ"]);
  const double torque_scale = static_cast<double>(eff.torqueScale());
  const int level[6] = {0, 0, 1, 3, 3, 2};  // default CA_PRIO
  ControlAllocator alloc;
  ASSERT_TRUE(alloc.setEffectiveness(eff));
  ASSERT_EQ(alloc.levelOf(kYaw), 1);

  const AllocationMethod methods[3] = {AllocationMethod::Prioritized,
                                       AllocationMethod::PseudoInverseClip,
                                       AllocationMethod::SequentialDesaturation};
  Stats stats[3];
  Stats opt_stats;
  std::mt19937 rng(2024);
  std::uniform_real_distribution<float> U(-1.f, 1.f);
  std::uniform_real_distribution<float> Z(0.05f, 1.05f);
  int samples = 0;
  int tried = 0;
  int worst_iterations = 0;
  int lateral_scaled = 0;  // samples whose lateral pair was reached as a scaled demand
  double worst_ang_excess = 0.0;
  double worst_rp_perp = 0.0;  // roll/pitch torque across the demand, normalized
  double worst_lat_perp = 0.0;
  // By demand class: the first priority level the optimum cannot give in full (where the demand
  // saturates), the same statistics per method.
  int class_count[4] = {};
  int direction_traded[3] = {};  // samples a baseline wins by bending the roll/pitch direction
  Stats by_class[3][4];
  while (samples < 10000) {
    ++tried;
    const Vec3 torque(0.25f * U(rng), 0.25f * U(rng), 0.12f * U(rng));
    const Vec3 thrust(0.35f * U(rng), 0.35f * U(rng), -Z(rng));
    Eigen::Matrix<double, 6, 1> d;
    d.head<3>() = torque.cast<double>();
    d.tail<3>() = thrust.cast<double>();
    const Reference ref = referenceOptimum(eff, d, level);
    const std::array<double, 4> opt = classErrors(d, ref.achieved, level);
    if (opt[0] + opt[1] + opt[2] + opt[3] < 1e-6) {
      continue;  // feasible: not part of this comparison
    }
    ++samples;
    // Zero roll/pitch torque is attainable on this airframe, so the first level always keeps the
    // demand's direction in the optimum.
    ASSERT_LT(ref.distance[0], 1e-9) << "sample " << samples;
    ASSERT_NEAR(ref.achieved(0), ref.scale[0] * d(0), 1e-8) << "sample " << samples;
    ASSERT_NEAR(ref.achieved(1), ref.scale[0] * d(1), 1e-8) << "sample " << samples;
    opt_stats.add(opt);
    int cut = 0;
    while (cut < 3 && ref.scale[static_cast<size_t>(cut)] > 1.0 - 1e-9 &&
           ref.distance[static_cast<size_t>(cut)] < 1e-9) {
      ++cut;
    }
    ++class_count[cut];
    std::array<double, 4> errors[3];
    bool keeps_rp_direction[3] = {};  // achieved roll/pitch torque parallel to the demand's
    for (int m = 0; m < 3; ++m) {
      alloc.setMethod(methods[m]);
      const AllocationOutput o = alloc.allocate(torque, thrust);
      Eigen::Matrix<double, 6, 1> w;
      w.head<3>() = o.torque_achieved.cast<double>();
      w.tail<3>() = o.thrust_achieved.cast<double>();
      std::array<double, 4>& e = errors[m];
      e = classErrors(d, w, level);
      stats[m].add(e);
      by_class[m][cut].add(e);
      const Eigen::Vector3d accel_err =
          (d.head<3>() - o.torque_achieved.cast<double>()).cwiseQuotient(inertia) * torque_scale;
      stats[m].accel_sum += accel_err.norm();
      stats[m].accel_max = std::max(stats[m].accel_max, accel_err.norm());
      by_class[m][cut].accel_sum += accel_err.norm();
      const double angle = angleDeg(d(0), d(1), w(0), w(1));
      keeps_rp_direction[m] =
          std::fabs(d(0) * w(1) - d(1) * w(0)) < 1e-5 * std::hypot(d(0), d(1)) &&
          d(0) * w(0) + d(1) * w(1) >= 0.0;
      stats[m].rp_angle_sum += angle;
      stats[m].rp_angle_max = std::max(stats[m].rp_angle_max, angle);
      if (m == 0) {
        worst_iterations = std::max(worst_iterations, o.iterations);
        // Within 1 % of the optimum on the angular part (roll/pitch, yaw), per sample; 1e-5 of
        // float round-off allowed.
        const double ang = e[0] + e[1];
        const double ang_opt = opt[0] + opt[1];
        EXPECT_LE(ang, 1.01 * ang_opt + 1e-5) << "sample " << samples;
        EXPECT_LE(e[0], 1.01 * opt[0] + 1e-5) << "sample " << samples;
        worst_ang_excess = std::max(worst_ang_excess, ang - ang_opt);
        // Direction kept: the achieved roll/pitch torque is a non-negative multiple of the demand
        // (component across the demand ~ 0, positive dot product).
        const double dn = std::hypot(d(0), d(1));
        const double perp = std::fabs(d(0) * w(1) - d(1) * w(0)) / dn;
        EXPECT_LT(perp, 1e-5) << "sample " << samples;
        EXPECT_GT(d(0) * w(0) + d(1) * w(1), -1e-6 * dn) << "sample " << samples;
        worst_rp_perp = std::max(worst_rp_perp, perp);
        // The same for the lateral pair whenever the optimum reaches it as a scaled demand.
        if (ref.distance[3] < 1e-9) {
          ++lateral_scaled;
          const double ln = std::hypot(d(3), d(4));
          const double lperp = std::fabs(d(3) * w(4) - d(4) * w(3)) / ln;
          EXPECT_LT(lperp, 1e-5) << "sample " << samples;
          EXPECT_GT(d(3) * w(3) + d(4) * w(4), -1e-6 * ln) << "sample " << samples;
          worst_lat_perp = std::max(worst_lat_perp, lperp);
        }
      }
    }
    // Per sample, ours is lexicographically no worse than a baseline that keeps the roll/pitch
    // direction: at the first priority class where they differ (beyond round-off), ours has the
    // smaller error. A baseline that bends the direction solves a different problem and can come
    // out closer in L1 on roll/pitch while ours sits exactly on the optimum (1 sample of these
    // 10,000 under clang's draw order, none under gcc's; docs/allocation.md, "Quality
    // requirement"): those are counted, and ours is then still held to the optimum above.
    for (int m = 1; m < 3; ++m) {
      for (int k = 0; k < 4; ++k) {
        const double a = errors[0][static_cast<size_t>(k)];
        const double b = errors[m][static_cast<size_t>(k)];
        if (std::fabs(a - b) > 1e-5) {
          if (keeps_rp_direction[m]) {
            EXPECT_LT(a, b) << "sample " << samples << " method " << m << " class " << k;
          } else if (!(a < b)) {
            ++direction_traded[m];
          }
          break;
        }
      }
    }
    if (::testing::Test::HasFailure()) {
      return;
    }
  }
  const char* names[3] = {"prioritized", "pinv+clip", "seq. desaturation"};
  const char* classes[4] = {"roll/pitch", "yaw", "thrust z", "lateral"};
  std::printf("%d infeasible demands (of %d drawn), mean L1 error per axis class [normalized]:\n",
              samples, tried);
  std::printf("%-20s", "method");
  for (const char* c : classes) {
    std::printf(" %12s", c);
  }
  std::printf(" %12s %12s %14s %14s %12s %12s\n", "angular", "max ang.", "ang.acc rad/s2",
              "max ang.acc", "rp deg mean", "rp deg max");
  auto row = [&](const char* name, const Stats& s) {
    std::printf("%-20s", name);
    for (int k = 0; k < 4; ++k) {
      std::printf(" %12.6f", s.sum[k] / samples);
    }
    std::printf(" %12.6f %12.6f %14.3f %14.3f %12.3f %12.3f\n", s.ang_sum / samples,
                std::max(s.max[0], s.max[1]), s.accel_sum / samples, s.accel_max,
                s.rp_angle_sum / samples, s.rp_angle_max);
  };
  row("optimum (reference)", opt_stats);  // (no commands, so no acceleration or angle columns)
  for (int m = 0; m < 3; ++m) {
    row(names[m], stats[m]);
  }
  std::printf("worst angular excess over the optimum: %.3g; most simplex pivots: %d\n",
              worst_ang_excess, worst_iterations);
  std::printf(
      "worst roll/pitch torque across the demand: %.3g; lateral scaled in %d samples, "
      "worst across: %.3g\n",
      worst_rp_perp, lateral_scaled, worst_lat_perp);

  std::printf(
      "samples a baseline wins on the first differing class by bending the roll/pitch "
      "direction: pinv+clip %d, seq. desaturation %d\n",
      direction_traded[1], direction_traded[2]);
  // Rare, and only ever by the direction trade: a handful in 10,000 would mean the optimum got
  // worse.
  EXPECT_LE(direction_traded[1] + direction_traded[2], 5);
  std::printf(
      "by demand class (first level the optimum cannot give in full): samples, mean "
      "ang.acc error rad/s2 and mean L1 error per axis class, per method\n");
  for (int c = 0; c < 4; ++c) {
    std::printf("saturates at %-10s %5d", classes[c], class_count[c]);
    for (int m = 0; m < 3; ++m) {
      const double n = class_count[c] > 0 ? class_count[c] : 1;
      std::printf(" | %s %.2f", names[m], by_class[m][c].accel_sum / n);
      for (int k = 0; k < 4; ++k) {
        std::printf(" %.4f", by_class[m][c].sum[k] / n);
      }
    }
    std::printf("\n");
  }

  // Aggregate: ours within 1 % of the optimum on the angular part, and at least as good as both
  // baselines on every priority class that ranks above lateral thrust. Lateral thrust is what the
  // priority gives away first: there the optimum itself is worse than the baselines, and ours is
  // held to the optimum instead (docs/allocation.md, "Quality requirement").
  EXPECT_LE(stats[0].ang_sum, 1.01 * opt_stats.ang_sum + 1e-6 * samples);
  EXPECT_LE(stats[0].sum[3], 1.01 * opt_stats.sum[3]);
  for (int m = 1; m < 3; ++m) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_LE(stats[0].sum[k], stats[m].sum[k]) << names[m] << " " << classes[k];
    }
  }
  // By demand class: whichever level saturates first, ours loses the least angular acceleration,
  // and is no worse on that level and the ones above it (lateral thrust excepted, as above; the
  // levels below are what the saturated one takes its authority from).
  for (int c = 0; c < 4; ++c) {
    if (class_count[c] == 0) {
      continue;
    }
    for (int m = 1; m < 3; ++m) {
      EXPECT_LE(by_class[0][c].accel_sum, by_class[m][c].accel_sum)
          << names[m] << " demand class " << c;
      for (int k = 0; k <= std::min(c, 2); ++k) {
        EXPECT_LE(by_class[0][c].sum[k], by_class[m][c].sum[k] + 1e-6 * class_count[c])
            << names[m] << " demand class " << c << " axis class " << k;
      }
    }
  }
}
