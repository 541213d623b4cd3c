// Control allocation: body torque and 3-D thrust setpoints (normalized) to rotor commands.
//
// Methods (CA_METHOD):
//   0 PseudoInverseClip       u = clip(B+ d): PX4's CA_METHOD 0.
//   1 SequentialDesaturation  PX4's CA_METHOD 1 (airmode off): mix, then shift thrust z, roll,
//   pitch,
//                             yaw along their pseudo-inverse columns to unsaturate; lateral thrust
//                             is mixed in and never desaturated.
//   2 Prioritized (default)   exact prioritised allocation that keeps the direction of each
//   priority
//                             level: the pseudo-inverse when it fits the rotor limits, otherwise,
//                             level by level (roll/pitch, then yaw, then thrust z, then lateral by
//                             default), the largest scale s in [0, 1] such that the level achieves
//                             s times its demand, without changing what the higher levels achieved.
//                             One lexicographic LP (variables u and one s per level) solved by a
//                             bounded simplex. The commands are then moved toward the
//                             pseudo-inverse of the achieved wrench as far as the limits allow,
//                             which changes no achieved axis.
// Real-time: fixed-size storage inside the object, no heap, at most kMaxPivots simplex pivots.
// ControlAllocation uses an effectiveness owned elsewhere (the flight controller's airframe);
// ControlAllocator holds its own copy.
#pragma once

#include <array>
#include <cstdint>

#include "fullact/control_allocation/Effectiveness.hpp"
#include "fullact/control_allocation/detail/LexicographicSimplex.hpp"
#include "fullact/parameters/Parameters.hpp"

namespace fullact {

enum class AllocationMethod : int32_t {
  PseudoInverseClip = 0,
  SequentialDesaturation = 1,
  Prioritized = 2,
};

// CA_PRIO: which wrench axes give way first when the demand is not attainable (first = kept best).
enum class AllocationPriority : int32_t {
  RollPitchYawThrustLateral = 0,  // roll/pitch > yaw > thrust z > lateral thrust (default)
  RollPitchThrustYawLateral = 1,  // roll/pitch > thrust z > yaw > lateral thrust
  TorqueThrustLateral = 2,        // roll/pitch/yaw together > thrust z > lateral thrust
  TorqueThrust = 3,               // torque > 3-D thrust
};

struct ControlAllocatorParams {
  AllocationMethod method{AllocationMethod::Prioritized};                      // CA_METHOD
  AllocationPriority priority{AllocationPriority::RollPitchYawThrustLateral};  // CA_PRIO

  Result validate() const;
};

void readParams(const ParameterStore& store, ControlAllocatorParams& out);

// How the last allocation ended. Anything but Ok is also a status flag of the flight controller.
enum class AllocationStatus : uint8_t {
  Ok = 0,              // as the method defines it (for Prioritized: the LP's exact optimum)
  IterationLimit = 1,  // the LP stopped at its pivot limit: the best commands so far (in bounds)
  SolverFailed = 2,    // the LP refused its input: clipped pseudo-inverse used instead
};
const char* toString(AllocationStatus s);

// Wrench axes in PX4 row order.
enum WrenchAxis : int { kRoll = 0, kPitch = 1, kYaw = 2, kThrustX = 3, kThrustY = 4, kThrustZ = 5 };

struct AllocationOutput {
  std::array<float, kMaxRotors> u{};  // rotor commands; entries >= count are 0
  int count{0};
  Vec3 torque_achieved{0.f, 0.f, 0.f};     // normalized
  Vec3 thrust_achieved{0.f, 0.f, 0.f};     // normalized, body FRD
  Vec3 unallocated_torque{0.f, 0.f, 0.f};  // setpoint - achieved
  Vec3 unallocated_thrust{0.f, 0.f, 0.f};
  // Per axis (PX4 row order): the setpoint asked for more (positive) / less (negative) than
  // achieved. The rate controller stops integrating in a saturated direction (anti-windup).
  std::array<bool, 6> saturation_positive{};
  std::array<bool, 6> saturation_negative{};
  bool saturated{false};  // some axis not achieved
  int iterations{0};      // simplex pivots used (prioritized method)
  AllocationStatus status{AllocationStatus::Ok};
};

// The allocation over an effectiveness owned elsewhere (the flight controller's airframe,
// ActuatorEffectivenessRotors, so the 1.5 KB effectiveness exists once in the controller). The
// effectiveness must outlive the allocation, and setEffectiveness is called again after every
// change of it (a geometry load, a rotor failure): the LP's constant parts are taken from it then.
class ControlAllocation {
 public:
  ControlAllocation() { lp_.setWarmStart(true); }

  static constexpr int kMaxPivots = 64;
  static constexpr float kSaturationTolerance = 1e-5f;
  // Relative size of a pseudo-inverse entry that counts as 0 (float round-off of the 6 x 6 solve).
  static constexpr float kPseudoInverseRoundOff = 1e-5f;

  // Pivot budget of the prioritised method's LP, in [1, kMaxPivots] (default kMaxPivots): a board
  // with a tighter rate-loop budget lowers it, and tests use it to reach the limit on purpose.
  Result setPivotLimit(int pivots);
  int pivotLimit() const { return pivot_limit_; }

  // The prioritised method's LP starts from the basis the previous call ended on (default on:
  // successive rate-loop demands are close, so it usually needs a pivot or two instead of about
  // ten); off, every call starts cold from the pseudo-inverse. Same optimum either way.
  void setWarmStart(bool on) { lp_.setWarmStart(on); }

  // Uses `effectiveness` in place (valid() required; refused: the previous one kept). A temporary
  // is refused at compile time; ControlAllocator takes a copy instead.
  Result setEffectiveness(const Effectiveness& effectiveness);
  Result setEffectiveness(const Effectiveness&& effectiveness) = delete;

  Result setParams(const ControlAllocatorParams& params);  // refused: previous ones kept
  ControlAllocatorParams params() const { return {method_, priority_}; }

  void setMethod(AllocationMethod method) { method_ = method; }
  AllocationMethod method() const { return method_; }

  void setPriority(AllocationPriority priority);
  AllocationPriority priority() const { return priority_; }
  // Priority level (0 = kept best) of a wrench axis under the current priority, and the level
  // count.
  int levelOf(int axis) const;
  int levelCount() const;

  // Non-finite setpoint components are treated as 0. Without a valid effectiveness, returns zeros.
  AllocationOutput allocate(const Vec3& torque_sp, const Vec3& thrust_sp);

 protected:
  // The effectiveness in use is now `eff` (a copy of the one in use, the LP already set for it).
  void rebind(const Effectiveness* eff) { eff_ = eff; }
  bool bound() const { return eff_ != nullptr; }
  void configureLp();  // the parts of the LP that only change with geometry and priority

 private:
  using Wrench = Eigen::Matrix<float, 6, 1>;
  using Rotors = Effectiveness::RotorVector;
  Rotors allocatePseudoInverseClip(const Wrench& d) const;
  Rotors allocateSequentialDesaturation(const Wrench& d) const;
  // `achieved` gets the commands' wrench when the call computed it (the pseudo-inverse fits), else
  // is left alone.
  Rotors allocatePrioritized(const Wrench& d, int& iterations, AllocationStatus& status,
                             Wrench& achieved, bool& have_achieved);
  bool inBounds(const Rotors& u, float tol) const;

  const Effectiveness* eff_{nullptr};
  AllocationMethod method_{AllocationMethod::Prioritized};
  AllocationPriority priority_{AllocationPriority::RollPitchYawThrustLateral};
  int pivot_limit_{kMaxPivots};
  static constexpr int kMaxLevels = 4;
  // Structural variables: the rotor commands, then one scale per priority level. Two objectives per
  // level (see allocatePrioritized).
  LexicographicSimplex<float, 6, kMaxRotors + kMaxLevels, 2 * kMaxLevels> lp_{};
};

// The allocation with its own copy of the effectiveness: for a user without an airframe object
// (tools, tests, benchmarks).
class ControlAllocator : public ControlAllocation {
 public:
  ControlAllocator() = default;
  ControlAllocator(const ControlAllocator& other);
  ControlAllocator& operator=(const ControlAllocator& other);
  ~ControlAllocator() = default;

  // Takes a copy of the effectiveness (valid() required; refused: the previous one kept).
  Result setEffectiveness(const Effectiveness& effectiveness);
  const Effectiveness& effectiveness() const { return own_; }
  // Rotor failures (Effectiveness::setFailedRotors on the allocator's effectiveness): a failed
  // rotor's command is 0 from the next allocate() on. Refused: nothing changes.
  Result setFailedRotors(uint32_t mask);

 private:
  Effectiveness own_{};
};

// Reads CA_ROTOR_COUNT, CA_ROTORn_* and CA_R_REV from the store (see geometryFromParameters).
Result readGeometry(const ParameterStore& store, AirframeGeometry& out);

// CA_METHOD and CA_PRIO into the allocator (the geometry goes in through setEffectiveness).
Result configure(ControlAllocation& module, const ParameterStore& store);

}  // namespace fullact
