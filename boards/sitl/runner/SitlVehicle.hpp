// The simulated vehicle of one SITL flight: parameter store, plant and controller, set up from a
// scenario and stepped in lockstep. Front ends (fullact_sitl's scenario runner, an open-ended
// real-time session) own one and drive it: control() runs the controller on the measured state at
// the plant's time, advance() steps the plant with the commands it produced.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ParameterLayers.hpp"
#include "fullact/flight_controller/FlightController.hpp"
#include "fullact_sim/Simulator.hpp"
#include "scenario/Scenario.hpp"

namespace fullact::sitl {

// The plant takes the controller's rotor commands one to one. The model keeps its own constant
// because it does not depend on the flight library (a bug shared by plant and controller would
// cancel out in every closed-loop test); this is the one place both are seen.
static_assert(sim::kMaxRotors == fullact::kMaxRotors,
              "the SITL model and the controller must agree on the rotor count limit");

struct SetupOptions {
  std::string default_airframe;  // used when the scenario names none
  ParameterOverrides overrides;  // --set NAME=VALUE, applied after the airframe, scenario, variant
  std::optional<uint64_t> seed;  // replaces the scenario's seed
};

// The model's environment for a scenario (wind, walls, injected wrenches, rotor failures, sensor
// noise) with `seed`.
sim::EnvironmentDesc environmentOf(const Scenario& scenario, uint64_t seed);

// What the scenario asks of the vehicle it flies: walls stable at the step for its mass and
// inertia, failing rotors it has. false with `why` naming the file, line and key.
[[nodiscard]] bool checkEnvironment(const Scenario& scenario, const sim::VehicleDesc& vehicle,
                                    std::string& why);

// The controller's state estimate from a simulator state (float, as the firmware gets it).
VehicleState estimateOf(const sim::State& state);

// What a plant step found that ends the flight: nothing, a crash (an impact beyond the ground's
// crash limits, simulator().impact()) or a divergence (the state stopped being finite).
enum class PlantEvent : uint8_t { None, Crashed, Diverged };

class SitlVehicle {
 public:
  static constexpr double kDt = 1.0 / kScenarioStepHz;  // s, lockstep period: the rate loop's 1 kHz
  // Body rates beyond a radian per step are more than the step integrates faithfully (and no
  // multirotor spins at 160 turns per second): the flight has diverged even while its numbers are
  // still finite.
  static constexpr double kMaxBodyRate = 1.0 / kDt;  // rad/s

  SitlVehicle() = default;
  SitlVehicle(const SitlVehicle&) = delete;  // the controller holds a reference to the store
  SitlVehicle& operator=(const SitlVehicle&) = delete;

  // Layers the parameters (layerParameters), builds the plant from them and the scenario's
  // environment, initializes the controller and places the vehicle at the scenario's initial
  // position, velocity and heading, disarmed. false with `why` prefixed by the stage that refused.
  [[nodiscard]] bool setUp(const Scenario& scenario, const ScenarioVariant* variant,
                           const SetupOptions& options, std::string& why);

  // Arms, then either enters flight at once with the rotors at the hover command (`in_air`, as the
  // paper's simulations start) or, with `take_off`, takes off (else it idles on the ground until a
  // mode takes off).
  [[nodiscard]] bool launch(bool in_air, std::string& why) { return launch(in_air, true, why); }
  [[nodiscard]] bool launch(bool in_air, bool take_off, std::string& why);

  // One controller update at the plant's time on the measured (noisy) state; the rotor commands
  // are kept for advance().
  const FlightControllerOutput& control();
  // The measured state the last control() flew on (what a replay records).
  const VehicleState& lastEstimate() const { return estimate_; }
  // One plant step with the commands of the last control(). A crash is reported once, at the step
  // of the impact; a divergence at the first step whose state is not finite or spins faster than
  // kMaxBodyRate.
  PlantEvent advance();
  // The state before the last step: after a divergence, the last one the integration represented.
  const sim::State& previousState() const { return last_finite_; }
  // Geometry changes (CA_ROTOR*) made while armed, which the controller applies at the next
  // disarm; the front end reports them applied when kFcGeometryPending clears.
  std::vector<std::string>& deferredChanges() { return deferred_; }

  double time() const { return sim_.time(); }
  uint64_t timeUs() const;
  ParameterStore& parameters() { return store_; }
  const ParameterStore& parameters() const { return store_; }
  FlightController& controller() { return fc_; }
  const FlightController& controller() const { return fc_; }
  const sim::Simulator& simulator() const { return sim_; }
  const std::string& airframe() const { return airframe_; }  // the file the parameters came from
  uint64_t seed() const { return seed_; }

 private:
  ParameterStore store_;
  FlightController fc_{store_};
  sim::Simulator sim_;
  sim::Commands u_{};
  VehicleState estimate_{};
  // The dead rotors the board's motor feedback reports (failures[].detected), and from when.
  struct Reported {
    int rotor;
    double time_s;
  };
  std::vector<Reported> reported_;
  std::string airframe_;
  uint64_t seed_{0};
  sim::State last_finite_;
  bool crash_reported_{false};
  std::vector<std::string> deferred_;
};

}  // namespace fullact::sitl
