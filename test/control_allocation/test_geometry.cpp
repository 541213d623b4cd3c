// Airframe geometry, parameters and effectiveness.
#include <gtest/gtest.h>

#include <cmath>

#include "airframe_files.hpp"

using namespace fullact;

namespace {

AirframeGeometry twoRotors() {
  AirframeGeometry g;
  g.count = 2;
  g.rotors[0].position = Vec3(0.2f, 0.f, 0.f);
  g.rotors[0].ct = 5.f;
  g.rotors[1].position = Vec3(-0.2f, 0.f, 0.f);
  g.rotors[1].ct = 5.f;
  return g;
}

}  // namespace

// Rotor 0 of the paper hexarotor as the authors' MATLAB model builds it (docs/allocation.md): arm
// psi = 30 deg, sideward angle s = -30 deg turning -z_B about the inward arm direction, so the axis
// is (sin psi sin s, -cos psi sin s, -cos s) = (-0.25, 0.4330, -0.8660). Its yaw moment per newton
// of thrust is the lever's (p x a)_z = -L sin s = 0.2 m plus the drag's -KM a_z = -0.05 * 0.8660
// (CW, KM = -0.05): 0.1567 m, the two opposing (0.2433 m, adding, with the opposite sense).
TEST(Effectiveness, PaperHexaRotor0FollowsTheAuthorsModel) {
  const AirframeGeometry g = test::loadGeometry("paper_hexa.params");
  const Vec3 a = g.rotors[0].axis.normalized();
  EXPECT_NEAR(a.x(), -0.25f, 1e-5f);
  EXPECT_NEAR(a.y(), 0.4330127f, 1e-5f);
  EXPECT_NEAR(a.z(), -0.8660254f, 1e-5f);
  EXPECT_NEAR(g.rotors[0].position.x(), 0.4f * std::cos(deg2rad(30.f)), 1e-5f);
  EXPECT_NEAR(g.rotors[0].position.y(), 0.2f, 1e-5f);
  EXPECT_FLOAT_EQ(g.rotors[0].km, -0.05f);
  const Effectiveness eff = test::loadEffectiveness("paper_hexa.params");
  const auto& P = eff.physicalMatrix();
  EXPECT_NEAR(P(2, 0) / 26.365f, 0.2f - 0.05f * 0.8660254f, 1e-5f);  // 0.1567 m
  // Every rotor has the same yaw moment per newton, with alternating sign.
  for (int i = 0; i < 6; ++i) {
    const float expected = (i % 2 == 0 ? 1.f : -1.f) * 0.15669873f;
    EXPECT_NEAR(P(2, i) / 26.365f, expected, 1e-5f) << i;
  }
}

// The other tilted airframes of generate_airframes.py, against their own sources.
// hexa_x_tilt, as the PX4 fork's mixer geometry (hex_x_tilt.toml) and Gazebo model give it: front
// right (30 deg) (-0.25, 0.433, -0.866) counter-clockwise, right (90 deg) (0.5, 0, -0.866)
// clockwise. Yaw per newton at 30 deg: lever 0.243 * 0.5 = 0.1215 m plus drag 0.06 * 0.866, adding.
// quad_tilt, as the MATLAB simulator's tilted_quad.m: plus layout, rotor 0 on +x with sideward -20
// deg, (0, sin 20, -cos 20), clockwise; rotor 1 on +y with +10 deg, (sin 10, 0, -cos 10).
TEST(Effectiveness, TiltedAirframesFollowTheirSources) {
  const AirframeGeometry fork = test::loadGeometry("hexa_x_tilt.params");
  EXPECT_LT((fork.rotors[0].axis.normalized() - Vec3(-0.25f, 0.4330127f, -0.8660254f)).norm(),
            1e-5f);
  EXPECT_GT(fork.rotors[0].km, 0.f);
  EXPECT_LT((fork.rotors[1].axis.normalized() - Vec3(0.5f, 0.f, -0.8660254f)).norm(), 1e-5f);
  EXPECT_LT(fork.rotors[1].km, 0.f);
  const Effectiveness fork_eff = test::loadEffectiveness("hexa_x_tilt.params");
  EXPECT_NEAR(fork_eff.physicalMatrix()(2, 0) / fork.rotors[0].ct, 0.1215f + 0.06f * 0.8660254f,
              1e-5f);
  const AirframeGeometry quad = test::loadGeometry("quad_tilt.params");
  EXPECT_LT((quad.rotors[0].position - Vec3(0.25f, 0.f, 0.f)).norm(), 1e-6f);
  EXPECT_LT((quad.rotors[0].axis.normalized() -
             Vec3(0.f, std::sin(deg2rad(20.f)), -std::cos(deg2rad(20.f))))
                .norm(),
            1e-5f);
  EXPECT_LT(quad.rotors[0].km, 0.f);
  EXPECT_LT((quad.rotors[1].axis.normalized() -
             Vec3(std::sin(deg2rad(10.f)), 0.f, -std::cos(deg2rad(10.f))))
                .norm(),
            1e-5f);
}

TEST(Effectiveness, PaperHexaColumnByHand) {
  const Effectiveness eff = test::loadEffectiveness("paper_hexa.params");
  ASSERT_EQ(eff.rotorCount(), 6);
  // Rotor 1: arm at 90 deg, p = (0, 0.4, 0); sideward +30 deg about the inward arm direction
  // (0, -1, 0): axis (0.5, 0, -0.866); CCW so KM = +0.05. Force 26.365 a = (13.1825, 0, -22.8328).
  // Torque 26.365 (p x a) - 26.365 * 0.05 a with p x a = (-0.34641, 0, -0.2):
  // (-9.1331 - 0.6591, 0, -5.2730 + 1.1416).
  const auto& P = eff.physicalMatrix();
  EXPECT_NEAR(P(0, 1), -9.7922f, 1e-3f);
  EXPECT_NEAR(P(1, 1), 0.f, 1e-4f);
  EXPECT_NEAR(P(2, 1), -4.1314f, 1e-3f);
  EXPECT_NEAR(P(3, 1), 13.1825f, 1e-3f);
  EXPECT_NEAR(P(4, 1), 0.f, 1e-4f);
  EXPECT_NEAR(P(5, 1), -22.8328f, 1e-3f);
  EXPECT_NEAR(eff.maxThrust(), 6.f * 26.365f * std::cos(deg2rad(30.f)), 1e-2f);
  EXPECT_NEAR(eff.armLength(), 0.4f, 1e-5f);
  EXPECT_NEAR(eff.torqueScale(), eff.maxThrust() * 0.4f, 1e-3f);
  // Normalization: full command gives exactly -1 along z and nothing else (symmetric airframe).
  const Effectiveness::RotorVector ones = Effectiveness::RotorVector::Ones();
  const Eigen::Matrix<float, 6, 1> w = eff.matrix() * ones;
  EXPECT_NEAR(w(5), -1.f, 1e-6f);
  EXPECT_LT(w.head<5>().cwiseAbs().maxCoeff(), 1e-6f);
  EXPECT_NEAR(eff.matrix()(0, 1), P(0, 1) / eff.torqueScale(), 1e-6f);
  EXPECT_NEAR(eff.matrix()(3, 1), P(3, 1) / eff.maxThrust(), 1e-6f);
  EXPECT_TRUE(eff.fullyActuated());
  EXPECT_STREQ(eff.actuationMessage(), "");
  EXPECT_FLOAT_EQ(eff.uMin()(0), 0.0225f);
  EXPECT_FLOAT_EQ(eff.uMax()(0), 1.f);
  EXPECT_FLOAT_EQ(eff.uMax()(6), 0.f);  // unused column
  EXPECT_EQ(eff.matrix().col(6).norm(), 0.f);
}

TEST(Effectiveness, PseudoInverseIsARightInverseWhenFullRank) {
  for (const char* f : {"paper_hexa.params", "hexa_x_tilt.params", "omni_octo.params"}) {
    const Effectiveness eff = test::loadEffectiveness(f);
    EXPECT_EQ(eff.rank(), 6) << f;
    const Eigen::Matrix<float, 6, 6> I = eff.matrix() * eff.pseudoInverse();
    EXPECT_LT((I - Eigen::Matrix<float, 6, 6>::Identity()).cwiseAbs().maxCoeff(), 1e-4f) << f;
  }
}

TEST(Effectiveness, UnderactuatedAirframesAreReported) {
  for (const char* f : {"hexa_x.params", "quad_x.params", "quad_tilt.params"}) {
    const Effectiveness eff = test::loadEffectiveness(f);
    EXPECT_EQ(eff.rank(), 4) << f;
    EXPECT_FALSE(eff.fullyActuated()) << f;
    EXPECT_NE(std::string(eff.actuationMessage()).find("full-tilt"), std::string::npos);
    // The pseudo-inverse is still a Moore-Penrose inverse: B B+ B = B.
    const auto& B = eff.matrix();
    EXPECT_LT((B * eff.pseudoInverse() * B - B).cwiseAbs().maxCoeff(), 1e-4f) << f;
  }
}

TEST(Effectiveness, BidirectionalRotorsAndThrustUnit) {
  const Effectiveness eff = test::loadEffectiveness("omni_octo.params");
  ASSERT_EQ(eff.rotorCount(), 8);
  float fmax = 0.f;
  for (int i = 0; i < 8; ++i) {
    EXPECT_FLOAT_EQ(eff.uMin()(i), -1.f);
    fmax += std::fabs(eff.physicalMatrix()(5, i));
  }
  EXPECT_NEAR(eff.maxThrust(), fmax, 1e-3f);
}

TEST(Geometry, ValidationNamesTheProblemAndLeavesStateUnchanged) {
  Effectiveness eff;
  ASSERT_TRUE(eff.setGeometry(twoRotors()));
  const Effectiveness::Matrix before = eff.matrix();

  struct Case {
    const char* expect;
    void (*mutate)(AirframeGeometry&);
  };
  const Case cases[] = {
      {"zero", [](AirframeGeometry& g) { g.rotors[1].axis = Vec3::Zero(); }},
      {"NaN", [](AirframeGeometry& g) { g.rotors[0].position.x() = std::nanf(""); }},
      {"NaN", [](AirframeGeometry& g) { g.rotors[0].km = INFINITY; }},
      {"duplicate", [](AirframeGeometry& g) { g.rotors[1].position = g.rotors[0].position; }},
      {"out of range", [](AirframeGeometry& g) { g.count = 0; }},
      {"out of range", [](AirframeGeometry& g) { g.count = 13; }},
      {"CT", [](AirframeGeometry& g) { g.rotors[0].ct = 0.f; }},
      {"minimum", [](AirframeGeometry& g) { g.rotors[0].u_min = 1.f; }},
      {"minimum", [](AirframeGeometry& g) { g.rotors[0].u_min = -0.1f; }},
  };
  for (const Case& c : cases) {
    AirframeGeometry g = twoRotors();
    c.mutate(g);
    const Result r = eff.setGeometry(g);
    EXPECT_FALSE(r) << c.expect;
    EXPECT_NE(std::string(r.message).find(c.expect), std::string::npos) << r.message;
    EXPECT_EQ(eff.matrix(), before);
    EXPECT_EQ(eff.rotorCount(), 2);
  }
  // Coaxial pair (same point, opposite axes) is not a duplicate.
  AirframeGeometry g = twoRotors();
  g.rotors[1].position = g.rotors[0].position;
  g.rotors[1].axis = Vec3(0.f, 0.f, 1.f);
  EXPECT_TRUE(validateGeometry(g));
}

TEST(Geometry, FromParameters) {
  test::ParamMap m = test::readParams("omni_octo.params");
  AirframeGeometry g;
  ASSERT_TRUE(geometryFromParameters(&test::lookupParam, &m, g));
  EXPECT_EQ(g.count, 8);
  for (int i = 0; i < 8; ++i) {
    EXPECT_TRUE(g.rotors[static_cast<size_t>(i)].bidirectional);
  }
  EXPECT_FLOAT_EQ(g.rotors[3].ct, m["CA_ROTOR3_CT"]);
  EXPECT_FLOAT_EQ(g.rotors[3].axis.y(), m["CA_ROTOR3_AY"]);

  // Bit 2 only: rotor 2 bidirectional, the others not.
  m["CA_R_REV"] = 4.f;
  ASSERT_TRUE(geometryFromParameters(&test::lookupParam, &m, g));
  EXPECT_TRUE(g.rotors[2].bidirectional);
  EXPECT_FALSE(g.rotors[3].bidirectional);

  // Failures leave `out` unchanged.
  const AirframeGeometry keep = g;
  auto expectRefused = [&](test::ParamMap bad, const char* what) {
    AirframeGeometry out = keep;
    const Result r = geometryFromParameters(&test::lookupParam, &bad, out);
    EXPECT_FALSE(r) << what;
    EXPECT_EQ(out.count, keep.count) << what;
    EXPECT_EQ(out.rotors[0].position, keep.rotors[0].position) << what;
  };
  test::ParamMap bad = m;
  bad.erase("CA_ROTOR5_AZ");
  expectRefused(bad, "missing axis");
  bad = m;
  bad["CA_ROTOR_COUNT"] = 13.f;
  expectRefused(bad, "count 13");
  bad = m;
  bad["CA_ROTOR_COUNT"] = 0.f;
  expectRefused(bad, "count 0");
  bad = m;
  bad.erase("CA_ROTOR_COUNT");
  expectRefused(bad, "no count");
  bad = m;
  bad["CA_ROTOR0_CT"] = std::nanf("");
  expectRefused(bad, "NaN CT");
  bad = m;
  bad["CA_ROTOR1_AX"] = 0.f;
  bad["CA_ROTOR1_AY"] = 0.f;
  bad["CA_ROTOR1_AZ"] = 0.f;
  expectRefused(bad, "zero axis");
  EXPECT_FALSE(geometryFromParameters(nullptr, &m, g));

  // Fewer rotors than defined: only the first CA_ROTOR_COUNT are read; MIN is optional.
  m["CA_ROTOR_COUNT"] = 3.f;
  m.erase("CA_ROTOR0_MIN");
  ASSERT_TRUE(geometryFromParameters(&test::lookupParam, &m, g));
  EXPECT_EQ(g.count, 3);
  EXPECT_FLOAT_EQ(g.rotors[0].u_min, 0.f);
}

// The physical matrix (computed on demand from the geometry, not kept) is the normalized one in N m
// and N, column for column, with a failed rotor's column zero like its normalized one.
TEST(Effectiveness, PhysicalMatrixIsTheNormalizedOneInUnits) {
  for (const char* file : {"paper_hexa.params", "hexa_x_tilt.params", "hexa_x.params",
                           "quad_x.params", "quad_tilt.params", "omni_octo.params"}) {
    Effectiveness eff = test::loadEffectiveness(file);
    for (uint32_t mask : {0u, 1u, 1u << 2, 3u}) {
      ASSERT_TRUE(eff.setFailedRotors(mask)) << file;
      const Effectiveness::Matrix P = eff.physicalMatrix();
      const Effectiveness::Matrix& B = eff.matrix();
      const float scale = P.cwiseAbs().maxCoeff();
      ASSERT_GT(scale, 0.f);
      for (int j = 0; j < kMaxRotors; ++j) {
        for (int r = 0; r < 6; ++r) {
          const float unit = r < 3 ? eff.torqueScale() : eff.maxThrust();
          EXPECT_NEAR(P(r, j), B(r, j) * unit, 1e-6f * scale)
              << file << " row " << r << " col " << j;
        }
        if (j >= eff.rotorCount() || ((mask >> j) & 1u) != 0u) {
          EXPECT_EQ(P.col(j).cwiseAbs().maxCoeff(), 0.f) << file << " col " << j;
        }
      }
    }
  }
  EXPECT_EQ(Effectiveness{}.physicalMatrix().cwiseAbs().maxCoeff(), 0.f);
}
