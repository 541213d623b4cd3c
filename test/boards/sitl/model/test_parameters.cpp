// Building the simulated vehicle from the controller's parameters.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "fullact/parameters/Parameters.hpp"
#include "fullact_sim/FromParameters.hpp"
#include "param_file.hpp"
#include "sim_test_util.hpp"

using namespace simtest;

namespace {

struct ParamMap {
  std::map<std::string, float> values;
  static bool get(void* ctx, const char* name, float* out) {
    const auto* self = static_cast<const ParamMap*>(ctx);
    const auto it = self->values.find(name);
    if (it == self->values.end()) {
      return false;
    }
    *out = it->second;
    return true;
  }
};

// The paper hexarotor written as parameters.
ParamMap paperParams() {
  const VehicleDesc v = paperHexarotor();
  ParamMap p;
  p.values["CA_ROTOR_COUNT"] = 6.f;
  p.values["CA_R_REV"] = 0.f;
  for (size_t i = 0; i < v.rotors.size(); ++i) {
    const RotorDesc& r = v.rotors[i];
    const std::string n = "CA_ROTOR" + std::to_string(i) + "_";
    p.values[n + "PX"] = static_cast<float>(r.position.x());
    p.values[n + "PY"] = static_cast<float>(r.position.y());
    p.values[n + "PZ"] = static_cast<float>(r.position.z());
    p.values[n + "AX"] = static_cast<float>(r.axis.x());
    p.values[n + "AY"] = static_cast<float>(r.axis.y());
    p.values[n + "AZ"] = static_cast<float>(r.axis.z());
    p.values[n + "CT"] = static_cast<float>(r.maxThrust());
    p.values[n + "KM"] = static_cast<float>(r.km);
    p.values[n + "MIN"] = static_cast<float>(r.minCommand());
  }
  // The SIH_* values from the parameter table's defaults.
  for (const fullact::ParamMeta& m : fullact::kParamMeta) {
    if (std::string(m.name).rfind("SIH_", 0) == 0) {
      p.values[m.name] = m.default_value;
    }
  }
  return p;
}

}  // namespace

TEST(SimParameters, SihDefaultsDescribeThePaperHexarotor) {
  const VehicleDesc v = paperHexarotor();
  auto def = [](const char* name) {
    fullact::ParamId id;
    EXPECT_TRUE(fullact::findParam(name, &id)) << name;
    return static_cast<double>(fullact::paramMeta(id).default_value);
  };
  EXPECT_NEAR(def("SIH_MASS"), v.mass, 1e-6);
  EXPECT_NEAR(def("SIH_IXX"), v.inertia(0, 0), 1e-7);
  EXPECT_NEAR(def("SIH_IYY"), v.inertia(1, 1), 1e-7);
  EXPECT_NEAR(def("SIH_IZZ"), v.inertia(2, 2), 1e-7);
  EXPECT_EQ(def("SIH_IXY"), 0.0);
  EXPECT_NEAR(def("SIH_T_TAU_UP"), v.rotors[0].tau_up, 1e-9);
  EXPECT_NEAR(def("SIH_T_TAU_DN"), v.rotors[0].tau_down, 1e-9);
  EXPECT_NEAR(def("SIH_W_MAX"), v.rotors[0].w_max, 1e-3);
  EXPECT_NEAR(def("SIH_KDV"), v.drag_linear, 1e-9);
  EXPECT_NEAR(def("SIH_KDW"), v.drag_angular, 1e-9);
  EXPECT_NEAR(def("SIH_ROD_X"), v.contact_point.x(), 1e-7);
}

TEST(SimParameters, ParametersReproduceThePaperHexarotor) {
  ParamMap p = paperParams();
  VehicleDesc v;
  std::string why;
  ASSERT_TRUE(vehicleFromParameters(&ParamMap::get, &p, v, why)) << why;
  const VehicleDesc ref = paperHexarotor();
  ASSERT_EQ(v.rotors.size(), 6u);
  EXPECT_NEAR(v.mass, ref.mass, 1e-6);
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_LT((v.rotors[i].position - ref.rotors[i].position).norm(), 1e-6);
    EXPECT_LT((v.rotors[i].axis - ref.rotors[i].axis).norm(), 1e-6);
    EXPECT_NEAR(v.rotors[i].maxThrust(), ref.rotors[i].maxThrust(), 1e-4);
    EXPECT_NEAR(v.rotors[i].km, ref.rotors[i].km, 1e-7);
    EXPECT_NEAR(v.rotors[i].w_min, ref.rotors[i].w_min, 1e-2);
    EXPECT_FALSE(v.rotors[i].bidirectional);
  }
  // And it hovers at the same command.
  EXPECT_NEAR(hoverCommand(v), hoverCommand(ref), 1e-6);
}

// The controller's airframe file for the paper hexarotor and the model's built-in description
// agree: the plant flies exactly the geometry the allocation is given.
TEST(SimParameters, PaperAirframeFileMatchesBuiltInHexarotor) {
  // Read with the boards' loader, as fullact_sitl does; the SIH_* values not in the file keep the
  // table defaults.
  fullact::ParameterStore store;
  const fullact::board::ParamFileResult r = fullact::board::loadParamFile(
      store, std::string(FULLACT_SOURCE_DIR) + "/boards/airframes/paper_hexa.params");
  ASSERT_TRUE(r.ok) << r.error;
  VehicleDesc v;
  std::string why;
  ASSERT_TRUE(vehicleFromParameters(&fullact::ParameterStore::lookup, &store, v, why)) << why;
  const VehicleDesc ref = paperHexarotor();
  ASSERT_EQ(v.rotors.size(), ref.rotors.size());
  EXPECT_NEAR(v.mass, ref.mass, 1e-5);
  for (size_t i = 0; i < ref.rotors.size(); ++i) {
    EXPECT_LT((v.rotors[i].position - ref.rotors[i].position).norm(), 1e-5) << i;
    EXPECT_LT((v.rotors[i].axis - ref.rotors[i].axis).norm(), 1e-5) << i;
    EXPECT_NEAR(v.rotors[i].km, ref.rotors[i].km, 1e-6) << i;
    EXPECT_NEAR(v.rotors[i].maxThrust(), ref.rotors[i].maxThrust(), 1e-3) << i;
    EXPECT_NEAR(v.rotors[i].w_min, ref.rotors[i].w_min, 0.1) << i;
  }
}

TEST(SimParameters, ReversibleBitsAndAxisNormalisation) {
  ParamMap p = paperParams();
  p.values["CA_R_REV"] = 5.f;  // rotors 0 and 2
  p.values["CA_ROTOR1_AX"] *= 3.f;
  p.values["CA_ROTOR1_AY"] *= 3.f;
  p.values["CA_ROTOR1_AZ"] *= 3.f;
  VehicleDesc v;
  std::string why;
  ASSERT_TRUE(vehicleFromParameters(&ParamMap::get, &p, v, why)) << why;
  EXPECT_TRUE(v.rotors[0].bidirectional);
  EXPECT_FALSE(v.rotors[1].bidirectional);
  EXPECT_TRUE(v.rotors[2].bidirectional);
  EXPECT_EQ(v.rotors[0].w_min, 0.0);
  EXPECT_NEAR(v.rotors[1].axis.norm(), 1.0, 1e-12);
}

TEST(SimParameters, MissingOrBadParametersAreRefusedAndLeaveTheOutputAlone) {
  const VehicleDesc before = paperHexarotor();
  struct Case {
    const char* name;
    float value;  // NaN: remove the parameter
    const char* expect;
  };
  const float kRemove = std::numeric_limits<float>::quiet_NaN();
  const Case cases[] = {{"CA_ROTOR_COUNT", kRemove, "CA_ROTOR_COUNT missing"},
                        {"CA_ROTOR3_KM", kRemove, "CA_ROTOR3_KM missing"},
                        {"SIH_MASS", kRemove, "SIH_MASS missing"},
                        {"CA_ROTOR_COUNT", 0.f, "CA_ROTOR_COUNT"},
                        {"CA_ROTOR_COUNT", 13.f, "CA_ROTOR_COUNT"},
                        {"CA_ROTOR_COUNT", 2.5f, "CA_ROTOR_COUNT"},
                        {"CA_R_REV", -1.f, "CA_R_REV"},
                        {"CA_ROTOR2_AX", 0.f, ""},  // patched below: a zero axis
                        {"CA_ROTOR0_MIN", 1.f, "CA_ROTOR0_MIN"},
                        {"CA_ROTOR0_CT", 0.f, "kf"},
                        {"SIH_MASS", -1.f, "mass"},
                        {"SIH_W_MAX", 0.f, "SIH_W_MAX"}};
  for (const Case& c : cases) {
    ParamMap p = paperParams();
    std::string expect = c.expect;
    if (std::string(c.name) == "CA_ROTOR2_AX") {
      p.values["CA_ROTOR2_AX"] = 0.f;
      p.values["CA_ROTOR2_AY"] = 0.f;
      p.values["CA_ROTOR2_AZ"] = 0.f;
      expect = "CA_ROTOR2_AX";
    } else if (std::isnan(c.value)) {
      p.values.erase(c.name);
    } else {
      p.values[c.name] = c.value;
    }
    VehicleDesc v = before;
    std::string err;
    EXPECT_FALSE(vehicleFromParameters(&ParamMap::get, &p, v, err)) << c.name;
    EXPECT_NE(err.find(expect), std::string::npos) << c.name << ": got '" << err << "'";
    EXPECT_FALSE(err.empty()) << c.name;
    EXPECT_EQ(v.mass, before.mass) << c.name;
    EXPECT_EQ(v.rotors.size(), before.rotors.size()) << c.name;
  }
  VehicleDesc v;
  std::string why;
  EXPECT_FALSE(vehicleFromParameters(nullptr, nullptr, v, why));
  EXPECT_FALSE(why.empty());
}
