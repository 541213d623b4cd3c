// ControlAllocator: exact reproduction when feasible, priorities, bounds, flags, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "airframe_files.hpp"
#include "fullact/control_allocation/ControlAllocator.hpp"

using namespace fullact;

namespace {

const char* const kAllAirframes[] = {"paper_hexa.params", "hexa_x_tilt.params", "hexa_x.params",
                                     "quad_x.params",     "quad_tilt.params",   "omni_octo.params"};
const AllocationMethod kMethods[] = {AllocationMethod::PseudoInverseClip,
                                     AllocationMethod::SequentialDesaturation,
                                     AllocationMethod::Prioritized};

ControlAllocator makeAllocator(const char* file,
                               AllocationMethod m = AllocationMethod::Prioritized) {
  ControlAllocator a;
  EXPECT_TRUE(a.setEffectiveness(test::loadEffectiveness(file)));
  a.setMethod(m);
  return a;
}

Eigen::Matrix<float, 6, 1> wrenchOf(const AllocationOutput& o) {
  Eigen::Matrix<float, 6, 1> w;
  w.head<3>() = o.torque_achieved;
  w.tail<3>() = o.thrust_achieved;
  return w;
}

}  // namespace

// Any wrench made by commands inside the limits is reproduced to 1e-5, on every airframe.
TEST(ControlAllocator, FeasibleDemandsAreReproducedExactly) {
  for (const char* file : kAllAirframes) {
    ControlAllocator a = makeAllocator(file);
    const Effectiveness& eff = a.effectiveness();
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> U(0.f, 1.f);
    float worst = 0.f;
    for (int k = 0; k < 10000; ++k) {
      Effectiveness::RotorVector u = Effectiveness::RotorVector::Zero();
      for (int i = 0; i < eff.rotorCount(); ++i) {
        u(i) = eff.uMin()(i) + (eff.uMax()(i) - eff.uMin()(i)) * U(rng);
      }
      const Eigen::Matrix<float, 6, 1> d = eff.matrix() * u;
      const AllocationOutput o = a.allocate(d.head<3>(), d.tail<3>());
      const float err = (wrenchOf(o) - d).cwiseAbs().maxCoeff();
      worst = err > worst ? err : worst;
      EXPECT_FALSE(o.saturated) << file << " sample " << k << " err " << err;
      for (int i = 0; i < eff.rotorCount(); ++i) {
        ASSERT_GE(o.u[static_cast<size_t>(i)], eff.uMin()(i)) << file;
        ASSERT_LE(o.u[static_cast<size_t>(i)], eff.uMax()(i)) << file;
      }
      if (::testing::Test::HasFailure()) {
        return;
      }
    }
    EXPECT_LT(worst, 1e-5f) << file;
  }
}

TEST(ControlAllocator, HoverOnThePaperHexaIsEvenAndAllMethodsAgree) {
  for (AllocationMethod m : kMethods) {
    ControlAllocator a = makeAllocator("paper_hexa.params", m);
    const AllocationOutput o = a.allocate(Vec3::Zero(), Vec3(0.f, 0.f, -0.5316f));
    EXPECT_EQ(o.count, 6);
    for (int i = 0; i < 6; ++i) {
      // Normalized thrust 1 = all rotors at 1, so hover thrust h needs u = h on every rotor.
      EXPECT_NEAR(o.u[static_cast<size_t>(i)], 0.5316f, 1e-5f);
    }
    for (int i = 6; i < kMaxRotors; ++i) {
      EXPECT_EQ(o.u[static_cast<size_t>(i)], 0.f);
    }
    EXPECT_FALSE(o.saturated);
  }
}

// Lateral thrust beyond the attainable set: the prioritised method keeps torque and normal thrust
// exactly and gives up lateral thrust only, flagging the lateral axis in the right direction.
TEST(ControlAllocator, LateralGivesWayFirst) {
  ControlAllocator a = makeAllocator("paper_hexa.params");
  const Vec3 torque(0.02f, -0.01f, 0.005f);
  const Vec3 thrust(0.6f, 0.f, -0.5f);
  const AllocationOutput o = a.allocate(torque, thrust);
  EXPECT_TRUE(o.saturated);
  EXPECT_LT((o.torque_achieved - torque).cwiseAbs().maxCoeff(), 1e-5f);
  EXPECT_NEAR(o.thrust_achieved.z(), -0.5f, 1e-5f);
  EXPECT_GT(o.thrust_achieved.x(), 0.05f);
  EXPECT_LT(o.thrust_achieved.x(), 0.6f);
  EXPECT_TRUE(o.saturation_positive[kThrustX]);
  EXPECT_FALSE(o.saturation_negative[kThrustX]);
  for (int axis : {kRoll, kPitch, kYaw, kThrustZ}) {
    EXPECT_FALSE(o.saturation_positive[static_cast<size_t>(axis)]) << axis;
    EXPECT_FALSE(o.saturation_negative[static_cast<size_t>(axis)]) << axis;
  }
  EXPECT_NEAR(o.unallocated_thrust.x(), 0.6f - o.thrust_achieved.x(), 1e-6f);

  // PX4's sequential desaturation does not desaturate lateral thrust: it loses torque instead.
  a.setMethod(AllocationMethod::SequentialDesaturation);
  const AllocationOutput p = a.allocate(torque, thrust);
  EXPECT_GT((p.torque_achieved - torque).cwiseAbs().maxCoeff(), 1e-3f);
}

// Yaw authority of the paper hexa at hover, by hand. Each rotor gives kappa = 0.1567 m of yaw per
// newton (lever 0.2 m against drag 0.0433 m, test_geometry), with the sign alternating. Zero roll,
// pitch and lateral force leave the even rotors one thrust T_e and the odd ones T_o; hover needs
// 3 (T_e + T_o) cos 30 = 72.83 N, i.e. T_e + T_o = 28.03 N. The most yaw, 3 kappa (T_e - T_o), is
// at T_e = 26.365 N (full), T_o = 1.668 N: 74.09 N * 0.1567 m = 11.61 N m (18.03 N m with the
// opposite tilt sense, whose kappa is 0.2433 m). Thrust z ranked above yaw, so the scale falls on
// yaw.
TEST(ControlAllocator, PaperHexaYawAuthorityAtHoverByHand) {
  ControlAllocator a = makeAllocator("paper_hexa.params");
  a.setPriority(AllocationPriority::RollPitchThrustYawLateral);
  const float weight = 7.427f * kGravity;
  const float hover = weight / a.effectiveness().maxThrust();
  const float kappa = 0.2f - 0.05f * std::cos(deg2rad(30.f));
  const float t_odd = weight / (3.f * std::cos(deg2rad(30.f))) - 26.365f;
  const float expected = 3.f * kappa * (26.365f - t_odd);
  EXPECT_NEAR(expected, 11.61f, 0.01f);
  for (float sign : {1.f, -1.f}) {
    const AllocationOutput o = a.allocate(Vec3(0.f, 0.f, sign), Vec3(0.f, 0.f, -hover));
    EXPECT_NEAR(o.torque_achieved.z() * a.effectiveness().torqueScale(), sign * expected,
                1e-3f * expected);
    EXPECT_NEAR(o.thrust_achieved.z(), -hover, 1e-5f);
    EXPECT_LT(o.torque_achieved.head<2>().cwiseAbs().maxCoeff(), 1e-5f);
    EXPECT_LT(o.thrust_achieved.head<2>().cwiseAbs().maxCoeff(), 1e-5f);
  }
}

// Full thrust demanded with a roll torque: thrust z gives way before roll and yaw.
TEST(ControlAllocator, ThrustGivesWayBeforeTorque) {
  ControlAllocator a = makeAllocator("paper_hexa.params");
  const Vec3 torque(0.05f, 0.f, 0.02f);
  const AllocationOutput o = a.allocate(torque, Vec3(0.f, 0.f, -1.f));
  EXPECT_LT((o.torque_achieved - torque).cwiseAbs().maxCoeff(), 1e-5f);
  EXPECT_GT(o.thrust_achieved.z(), -1.f + 1e-3f);
  EXPECT_TRUE(o.saturation_negative[kThrustZ]);  // asked for more negative z than achieved
  EXPECT_FALSE(o.saturation_positive[kThrustZ]);

  // With thrust z ranked above yaw, yaw gives way instead when both cannot hold.
  a.setPriority(AllocationPriority::RollPitchThrustYawLateral);
  const AllocationOutput q = a.allocate(Vec3(0.f, 0.f, 0.3f), Vec3(0.f, 0.f, -0.9f));
  EXPECT_NEAR(q.thrust_achieved.z(), -0.9f, 1e-5f);
  EXPECT_LT(q.torque_achieved.z(), 0.3f - 1e-3f);
  a.setPriority(AllocationPriority::RollPitchYawThrustLateral);
  const AllocationOutput r = a.allocate(Vec3(0.f, 0.f, 0.3f), Vec3(0.f, 0.f, -0.9f));
  EXPECT_GT(r.torque_achieved.z(), q.torque_achieved.z() + 1e-3f);
  EXPECT_GT(r.thrust_achieved.z(), -0.9f + 1e-3f);
}

// A roll/pitch demand beyond the limits is scaled, not rotated: at hover thrust on the paper hexa,
// (0.4, 0.1) comes out as s (0.4, 0.1) with 0 < s < 1, i.e. still four times more roll than pitch.
TEST(ControlAllocator, SaturatedRollPitchKeepsItsDirection) {
  ControlAllocator a = makeAllocator("paper_hexa.params");
  const AllocationOutput o = a.allocate(Vec3(0.4f, 0.1f, 0.f), Vec3(0.f, 0.f, -0.53f));
  EXPECT_TRUE(o.saturation_positive[kRoll]);
  EXPECT_TRUE(o.saturation_positive[kPitch]);
  const float s = o.torque_achieved.x() / 0.4f;
  EXPECT_GT(s, 0.05f);
  EXPECT_LT(s, 1.f);
  EXPECT_NEAR(o.torque_achieved.y(), s * 0.1f, 1e-6f);
  // The mirrored demand gives the mirrored answer (the hexa is symmetric about its x-z plane).
  const AllocationOutput m = a.allocate(Vec3(0.4f, -0.1f, 0.f), Vec3(0.f, 0.f, -0.53f));
  EXPECT_NEAR(m.torque_achieved.x(), o.torque_achieved.x(), 1e-5f);
  EXPECT_NEAR(m.torque_achieved.y(), -o.torque_achieved.y(), 1e-5f);
}

// On every fully actuated airframe and priority, the first level (roll/pitch, or the whole torque)
// is achieved as s times its demand, 0 <= s <= 1, however far beyond the limits the demand is.
TEST(ControlAllocator, FirstLevelIsAScaledDemandOnEveryPriority) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> U(-1.f, 1.f);
  for (const char* file : {"paper_hexa.params", "hexa_x_tilt.params", "omni_octo.params"}) {
    for (int prio = 0; prio < 4; ++prio) {
      ControlAllocator a = makeAllocator(file);
      ASSERT_TRUE(a.setParams({a.method(), static_cast<AllocationPriority>(prio)}));
      const int axes = a.levelOf(kYaw) == 0 ? 3 : 2;
      int scaled = 0;
      for (int k = 0; k < 2000; ++k) {
        const Vec3 t(2.f * U(rng), 2.f * U(rng), U(rng));
        const Vec3 f(0.5f * U(rng), 0.5f * U(rng), -0.5f + 0.5f * U(rng));
        const AllocationOutput o = a.allocate(t, f);
        Eigen::Vector3f dv = t;
        Eigen::Vector3f av = o.torque_achieved;
        if (axes == 2) {
          dv.z() = 0.f;
          av.z() = 0.f;
        }
        const float dn = dv.norm();
        const float s = av.dot(dv) / (dn * dn);
        const float across = (av - s * dv).norm();
        ASSERT_LT(across, 1e-5f) << file << " prio " << prio << " sample " << k;
        ASSERT_GE(s, -1e-5f) << file << " prio " << prio << " sample " << k;
        ASSERT_LE(s, 1.f + 1e-5f) << file << " prio " << prio << " sample " << k;
        scaled += s < 1.f - 1e-3f ? 1 : 0;
      }
      EXPECT_GT(scaled, 100) << file << " prio " << prio;  // the case is really exercised
    }
  }
}

TEST(ControlAllocator, EveryMethodRespectsTheLimitsAndReportsTheTruth) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> U(-1.f, 1.f);
  for (const char* file : kAllAirframes) {
    for (AllocationMethod m : kMethods) {
      ControlAllocator a = makeAllocator(file, m);
      const Effectiveness& eff = a.effectiveness();
      for (int k = 0; k < 2000; ++k) {
        const Vec3 t(0.4f * U(rng), 0.4f * U(rng), 0.3f * U(rng));
        const Vec3 f(0.5f * U(rng), 0.5f * U(rng), -0.6f + 0.6f * U(rng));
        const AllocationOutput o = a.allocate(t, f);
        Effectiveness::RotorVector u = Effectiveness::RotorVector::Zero();
        for (int i = 0; i < eff.rotorCount(); ++i) {
          u(i) = o.u[static_cast<size_t>(i)];
          ASSERT_GE(u(i), eff.uMin()(i));
          ASSERT_LE(u(i), eff.uMax()(i));
        }
        const Eigen::Matrix<float, 6, 1> w = eff.matrix() * u;
        ASSERT_LT((w - wrenchOf(o)).cwiseAbs().maxCoeff(), 1e-6f);
        Eigen::Matrix<float, 6, 1> d;
        d.head<3>() = t;
        d.tail<3>() = f;
        for (int r = 0; r < 6; ++r) {
          const float e = d(r) - w(r);
          ASSERT_EQ(o.saturation_positive[static_cast<size_t>(r)],
                    e > ControlAllocator::kSaturationTolerance);
          ASSERT_EQ(o.saturation_negative[static_cast<size_t>(r)],
                    e < -ControlAllocator::kSaturationTolerance);
        }
      }
    }
  }
}

// Underactuated airframe: lateral thrust cannot be made; the prioritised method still reproduces
// torque and normal thrust exactly and flags lateral.
TEST(ControlAllocator, FlatHexaDropsOnlyLateralThrust) {
  ControlAllocator a = makeAllocator("hexa_x.params");
  const Vec3 t(0.03f, -0.02f, 0.01f);
  const AllocationOutput o = a.allocate(t, Vec3(0.1f, -0.1f, -0.5f));
  EXPECT_LT((o.torque_achieved - t).cwiseAbs().maxCoeff(), 1e-5f);
  EXPECT_NEAR(o.thrust_achieved.z(), -0.5f, 1e-5f);
  EXPECT_NEAR(o.thrust_achieved.x(), 0.f, 1e-6f);
  EXPECT_TRUE(o.saturation_positive[kThrustX]);
  EXPECT_TRUE(o.saturation_negative[kThrustY]);
}

// A pivot budget too small for an unattainable demand: the LP stops early and says so; the commands
// are still within the rotor limits and the achieved wrench is reported truthfully. With the full
// budget the same demand ends Ok.
TEST(ControlAllocator, AnIterationLimitIsReportedNotHidden) {
  ControlAllocator a = makeAllocator("paper_hexa.params");
  const Vec3 torque(0.4f, -0.3f, 0.2f);
  const Vec3 thrust(0.3f, 0.2f, -0.9f);
  const AllocationOutput full = a.allocate(torque, thrust);
  ASSERT_EQ(full.status, AllocationStatus::Ok);
  ASSERT_GT(full.iterations, 1);
  // A new allocator: the first one would start this demand from its optimal basis (no pivot).
  a = makeAllocator("paper_hexa.params");
  ASSERT_TRUE(a.setPivotLimit(1));
  const AllocationOutput cut = a.allocate(torque, thrust);
  EXPECT_EQ(cut.status, AllocationStatus::IterationLimit);
  EXPECT_EQ(cut.iterations, 1);
  const Effectiveness& eff = a.effectiveness();
  Eigen::Matrix<float, 6, 1> w = Eigen::Matrix<float, 6, 1>::Zero();
  for (int i = 0; i < eff.rotorCount(); ++i) {
    const float u = cut.u[static_cast<size_t>(i)];
    EXPECT_GE(u, eff.uMin()(i) - 1e-6f);
    EXPECT_LE(u, eff.uMax()(i) + 1e-6f);
    w += eff.matrix().col(i) * u;
  }
  EXPECT_TRUE(w.head<3>().isApprox(cut.torque_achieved, 1e-5f));
  EXPECT_STREQ(toString(cut.status), "iteration_limit");
  EXPECT_FALSE(a.setPivotLimit(0));
  EXPECT_FALSE(a.setPivotLimit(65));
  EXPECT_EQ(a.pivotLimit(), 1);
}

TEST(ControlAllocator, BadInput) {
  ControlAllocator a;
  // No effectiveness yet: zeros, nothing saturated claimed.
  const AllocationOutput none = a.allocate(Vec3(0.1f, 0.f, 0.f), Vec3(0.f, 0.f, -0.5f));
  EXPECT_EQ(none.count, 0);
  EXPECT_FALSE(a.setEffectiveness(Effectiveness{}));

  a = makeAllocator("paper_hexa.params");
  auto params = [](int method, int prio) {
    return ControlAllocatorParams{static_cast<AllocationMethod>(method),
                                  static_cast<AllocationPriority>(prio)};
  };
  EXPECT_FALSE(a.setParams(params(3, 0)));
  EXPECT_FALSE(a.setParams(params(-1, 0)));
  EXPECT_EQ(a.method(), AllocationMethod::Prioritized);
  EXPECT_TRUE(a.setParams(params(1, 0)));
  EXPECT_EQ(a.method(), AllocationMethod::SequentialDesaturation);
  EXPECT_FALSE(a.setParams(params(1, 4)));
  EXPECT_EQ(a.method(), AllocationMethod::SequentialDesaturation);  // refused as a whole
  EXPECT_EQ(a.priority(), AllocationPriority::RollPitchYawThrustLateral);

  // NaN components are "no demand" on that axis.
  for (AllocationMethod m : kMethods) {
    a.setMethod(m);
    const AllocationOutput o =
        a.allocate(Vec3(std::nanf(""), 0.f, INFINITY), Vec3(0.f, std::nanf(""), -0.5f));
    const AllocationOutput ref = a.allocate(Vec3::Zero(), Vec3(0.f, 0.f, -0.5f));
    for (int i = 0; i < 6; ++i) {
      EXPECT_TRUE(std::isfinite(o.u[static_cast<size_t>(i)]));
      EXPECT_FLOAT_EQ(o.u[static_cast<size_t>(i)], ref.u[static_cast<size_t>(i)]);
    }
  }
}

// The first priority level's achieved torque (its axes only) split into the scale along its demand
// and the distance from the demand's line.
struct FirstLevel {
  float scale;
  float across;
};
FirstLevel firstLevel(const ControlAllocator& a, const Vec3& demand, const AllocationOutput& o) {
  Eigen::Vector3f dv = demand;
  Eigen::Vector3f av = o.torque_achieved;
  if (a.levelOf(kYaw) != 0) {
    dv.z() = 0.f;
    av.z() = 0.f;
  }
  const float s = av.dot(dv) / dv.squaredNorm();
  return {s, (av - s * dv).norm()};
}

// The warm start (from the previous call's basis) reaches the cold start's optimum on a random walk
// of demands with jumps (successive demands close, as in flight, and unrelated ones), on every
// priority, with far fewer pivots. On every call the first level is a non-negative multiple of its
// demand (under 1e-5 off its line). The whole achieved wrench agrees with the cold one within 1e-4
// on all but a few calls (none in the gcc release build; in the clang sanitizer build two of
// 24,000, where the cold solve's ~15 pivots left its first level about 1e-5 off the demand's line,
// the warm one on it, and the lower levels then differed).
TEST(ControlAllocator, WarmStartReachesTheColdOptimum) {
  int differ = 0;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> U(-1.f, 1.f);
  for (const char* file : {"paper_hexa.params", "omni_octo.params"}) {
    for (int prio = 0; prio < 4; ++prio) {
      ControlAllocator warm = makeAllocator(file);
      ControlAllocator cold = makeAllocator(file);
      cold.setWarmStart(false);
      ASSERT_TRUE(warm.setParams({warm.method(), static_cast<AllocationPriority>(prio)}));
      ASSERT_TRUE(cold.setParams({cold.method(), static_cast<AllocationPriority>(prio)}));
      Vec3 t(0.f, 0.f, 0.f);
      Vec3 f(0.f, 0.f, -0.5f);
      int warm_pivots = 0;
      int cold_pivots = 0;
      int saturated = 0;
      for (int k = 0; k < 3000; ++k) {
        if (k % 300 == 0) {  // a jump
          t = Vec3(0.4f * U(rng), 0.4f * U(rng), 0.2f * U(rng));
          f = Vec3(0.4f * U(rng), 0.4f * U(rng), -0.5f + 0.4f * U(rng));
        } else {
          t += 0.01f * Vec3(U(rng), U(rng), 0.5f * U(rng));
          f += 0.005f * Vec3(U(rng), U(rng), U(rng));
        }
        const AllocationOutput w = warm.allocate(t, f);
        const AllocationOutput c = cold.allocate(t, f);
        ASSERT_EQ(w.status, AllocationStatus::Ok) << file << " prio " << prio << " k " << k;
        ASSERT_EQ(c.status, AllocationStatus::Ok) << file << " prio " << prio << " k " << k;
        const FirstLevel fw = firstLevel(warm, t, w);
        ASSERT_LT(fw.across, 1e-5f) << file << " prio " << prio << " k " << k;
        // (The scale of a demand near zero carries the round-off of the division: only its sign.)
        ASSERT_GE(fw.scale, -1e-5f) << file << " prio " << prio << " k " << k;
        differ += (wrenchOf(w) - wrenchOf(c)).cwiseAbs().maxCoeff() < 1e-4f ? 0 : 1;
        warm_pivots += w.iterations;
        cold_pivots += c.iterations;
        saturated += c.saturated ? 1 : 0;
      }
      EXPECT_GT(saturated, 1000) << file << " prio " << prio;  // the LP path is exercised
      EXPECT_LT(warm_pivots, cold_pivots / 3) << file << " prio " << prio;
    }
  }
  EXPECT_LE(differ, 6);
}

// ControlAllocation (the flight controller's: over an effectiveness it does not own) and
// ControlAllocator (its own copy), and copies of the latter made by construction and by assignment,
// give the same commands bit for bit, call after call (the LP's warm start included), on every
// airframe and method, intact and after a rotor failure. A copy uses its own effectiveness: a
// failure set on the original does not reach it.
TEST(ControlAllocator, InPlaceAndOwnCopyGiveTheSameCommands) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> U(-1.f, 1.f);
  for (const char* file : kAllAirframes) {
    for (AllocationMethod m : kMethods) {
      Effectiveness eff = test::loadEffectiveness(file);
      ControlAllocation in_place;
      ASSERT_TRUE(in_place.setEffectiveness(eff));
      in_place.setMethod(m);
      ControlAllocator own = makeAllocator(file, m);
      ControlAllocator constructed(own);
      ControlAllocator assigned;
      assigned = own;
      ASSERT_NE(&constructed.effectiveness(), &own.effectiveness());
      ASSERT_NE(&assigned.effectiveness(), &own.effectiveness());
      for (int phase = 0; phase < 2; ++phase) {
        if (phase == 1) {  // rotor 1 fails: the in-place one is told again, the others fail it
          ASSERT_TRUE(eff.setFailedRotors(1u << 1));
          ASSERT_TRUE(in_place.setEffectiveness(eff));
          ASSERT_TRUE(own.setFailedRotors(1u << 1));
          EXPECT_EQ(constructed.effectiveness().failedRotors(), 0u);
          ASSERT_TRUE(constructed.setFailedRotors(1u << 1));
          ASSERT_TRUE(assigned.setFailedRotors(1u << 1));
        }
        for (int k = 0; k < 400; ++k) {
          const Vec3 t(0.3f * U(rng), 0.3f * U(rng), 0.1f * U(rng));
          const Vec3 f(0.3f * U(rng), 0.3f * U(rng), -0.5f + 0.4f * U(rng));
          const AllocationOutput a = in_place.allocate(t, f);
          for (ControlAllocator* other : {&own, &constructed, &assigned}) {
            const AllocationOutput b = other->allocate(t, f);
            ASSERT_EQ(a.u, b.u) << file << " method " << static_cast<int>(m) << " k " << k;
            ASSERT_EQ(a.iterations, b.iterations) << file << " k " << k;
            ASSERT_EQ(a.saturation_positive, b.saturation_positive) << file << " k " << k;
            ASSERT_EQ(a.saturation_negative, b.saturation_negative) << file << " k " << k;
          }
          if (phase == 1) {
            ASSERT_EQ(a.u[1], 0.f) << file;  // the failed rotor is not used
          }
        }
      }
    }
  }
  // Without an effectiveness, zeros.
  ControlAllocation none;
  EXPECT_EQ(none.allocate(Vec3(0.1f, 0.f, 0.f), Vec3(0.f, 0.f, -0.5f)).count, 0);
  const Effectiveness empty;
  EXPECT_FALSE(none.setEffectiveness(empty));
  EXPECT_EQ(none.allocate(Vec3(0.1f, 0.f, 0.f), Vec3(0.f, 0.f, -0.5f)).count, 0);
}
