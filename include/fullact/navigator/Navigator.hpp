// The navigator (PX4 navigator, for a local frame): for the auto modes it says where to fly next,
// as a position setpoint triplet (previous, current, next target) that the auto flight task turns
// into a jerk-limited trajectory. The commander decides the mode; the navigator only follows it:
//
//   AUTO_MISSION  the mission's items in order. A waypoint is reached within its acceptance radius
//                 (NAV_ACC_RAD when it gives none) horizontally, NAV_MC_ALT_RAD vertically and,
//                 when it has a heading, MIS_YAW_ERR in yaw; then its hold time runs, then the next
//                 item. A waypoint without hold time is flown through (the next one is given for
//                 the corner speed). After the last waypoint it holds there; a landing item lands.
//                 Started on the ground, it first takes off to MIS_TAKEOFF_ALT above home (or to
//                 the first item's altitude if that is a takeoff). Re-entering the mode resumes the
//                 item it left; a new mission, or re-arming after a finished one, starts from the
//                 first.
//   AUTO_LOITER   (Hold) stop where braking ends, or fly to the reposition target and hold it.
//   AUTO_TAKEOFF  climb above the point where it started to MIS_TAKEOFF_ALT above home (or the
//                 commanded altitude); then takeoffComplete() and it holds there.
//   AUTO_LAND     stop, then descend to the ground (home's altitude) and land.
//   AUTO_RTL      climb to RTL_RETURN_ALT above home (a higher altitude is kept), fly above home,
//                 land there.
// Other modes: no target (the manual and offboard tasks need none).
#pragma once

#include <cstdint>

#include "fullact/common/math.hpp"
#include "fullact/common/topics.hpp"
#include "fullact/navigator/Mission.hpp"
#include "fullact/parameters/Parameters.hpp"

namespace fullact {

struct NavigatorParams {
  float acceptance_radius{10.f};   // NAV_ACC_RAD [m], > 0
  float altitude_radius{0.8f};     // NAV_MC_ALT_RAD [m], > 0
  float yaw_error{deg2rad(12.f)};  // MIS_YAW_ERR [rad], >= 0
  float takeoff_altitude{2.5f};    // MIS_TAKEOFF_ALT [m], >= 0
  float return_altitude{60.f};     // RTL_RETURN_ALT [m], >= 0

  Result validate() const;
};

void readParams(const ParameterStore& store, NavigatorParams& out);

// What the navigator sees each step.
struct NavigatorInput {
  uint64_t time_us{0};
  NavState nav_state{NavState::AutoLoiter};
  Vec3 position{0.f, 0.f, 0.f};  // [m] NED
  float yaw{0.f};                // [rad]
  bool landed{true};
  HomePosition home{};
};

class Navigator {
 public:
  enum class RtlPhase : uint8_t { Climb, Return, Land };

  Result setParams(const NavigatorParams& params);  // refused: previous ones kept
  const NavigatorParams& params() const { return params_; }

  // The mission (Mission::set's checks); a new one restarts from its first item.
  Result setMission(const MissionItem* items, size_t count);
  void clearMission();
  const Mission& mission() const { return mission_; }

  // The parts of an accepted vehicle command the navigator keeps for the next activation of the
  // mode it selects: the reposition target (DO_REPOSITION), the takeoff altitude above home
  // (NAV_TAKEOFF), the landing point (NAV_LAND). Other commands are ignored.
  void handleCommand(const VehicleCommand& command);

  // One step: the targets for `in.nav_state` (restarted when the mode changed).
  const PositionSetpointTriplet& update(const NavigatorInput& in);
  const PositionSetpointTriplet& triplet() const { return triplet_; }

  // AUTO_TAKEOFF reached its altitude (until the mode changes).
  bool takeoffComplete() const { return takeoff_complete_; }
  // Item being flown (PX4 MISSION_CURRENT), -1 without a mission; the last item reached
  // (MISSION_ITEM_REACHED), -1 before the first; the mission done (holding at its last waypoint).
  int missionCurrent() const { return mission_.valid() ? static_cast<int>(index_) : -1; }
  int missionReached() const { return reached_index_; }
  bool missionFinished() const { return finished_; }
  RtlPhase rtlPhase() const { return rtl_phase_; }

 private:
  void activate(const NavigatorInput& in, NavState previous);
  void setCurrent(SetpointType type, const Vec3& position, float yaw, float radius);
  void stepMission(const NavigatorInput& in);
  void stepRtl(const NavigatorInput& in);
  void startItem(const NavigatorInput& in);
  void finishMission();
  float radiusOf(const MissionItem& item) const;
  float groundAltitude(const NavigatorInput& in) const;
  float takeoffTarget(const NavigatorInput& in, float altitude) const;
  bool reachedTakeoff(const NavigatorInput& in) const;

  NavigatorParams params_{};
  Mission mission_{};
  PositionSetpointTriplet triplet_{};
  NavState active_{NavState::Manual};
  bool active_valid_{false};

  // Mission progress.
  uint32_t mission_generation_{0};
  size_t index_{0};
  bool item_reached_{false};
  uint64_t reached_us_{0};
  int reached_index_{-1};
  bool finished_{false};
  bool inserted_takeoff_{false};  // a takeoff before the mission's first item (started landed)

  // Command targets for the next activation.
  bool reposition_pending_{false};
  Vec3 reposition_{kNaN, kNaN, kNaN};
  float reposition_yaw_{kNaN};
  float takeoff_altitude_cmd_{kNaN};
  Vec2 land_cmd_{kNaN, kNaN};

  bool takeoff_complete_{false};
  RtlPhase rtl_phase_{RtlPhase::Climb};
  float rtl_altitude_{0.f};
};

Result configure(Navigator& module, const ParameterStore& store);

}  // namespace fullact
