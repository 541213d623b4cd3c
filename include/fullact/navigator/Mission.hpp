// Mission items and their store (PX4 navigator's mission_item and the dataman's mission, in RAM):
// a fixed number of items, set as a whole (the MAVLink mission protocol uploads item by item into
// its own buffer and commits the mission here), read back item by item, cleared. Local NED metres
// and radians; the MAVLink link converts from MISSION_ITEM_INT's frames and degrees.
#pragma once

#include <cstddef>
#include <cstdint>

#include "fullact/common/math.hpp"

namespace fullact {

// The MAVLink command of an item (MAV_CMD_NAV_*).
enum class NavCommand : uint16_t {
  Waypoint = 16,  // MAV_CMD_NAV_WAYPOINT
  Land = 21,      // MAV_CMD_NAV_LAND
  Takeoff = 22,   // MAV_CMD_NAV_TAKEOFF
};

struct MissionItem {
  NavCommand command{NavCommand::Waypoint};
  // Waypoint: the point (all finite). Takeoff: z is the altitude to climb to, x and y are ignored
  // (it climbs where it is). Land: x and y (both NaN: where it is); z is ignored (home is the
  // ground).
  Vec3 position{kNaN, kNaN, kNaN};  // [m] NED
  float yaw{kNaN};                  // [rad], NaN: keep the heading (MAVLink param4)
  float acceptance_radius{kNaN};    // [m] horizontal, NaN or <= 0: NAV_ACC_RAD (param2)
  float hold_time{0.f};             // [s] at the waypoint once reached (param1)
};

// Checks one item on its own: command known, the fields its command needs finite, hold >= 0.
Result validateMissionItem(const MissionItem& item);

// The mission store's capacity, a compile-time constant (FULLACT_MISSION_MAX_ITEMS, default 16).
// PX4 keeps a mission in its dataman storage (SD card or flash), not in the navigator's RAM; this
// target has no such storage, so the whole mission lives in the controller's RAM, 28 B per item,
// and is sized for the short inspection and contact missions a fully-actuated vehicle flies. A
// board with more RAM defines a larger one.
#ifndef FULLACT_MISSION_MAX_ITEMS
#define FULLACT_MISSION_MAX_ITEMS 16
#endif

class Mission {
 public:
  static constexpr size_t kMaxItems = FULLACT_MISSION_MAX_ITEMS;
  static_assert(kMaxItems >= 2, "a mission needs room for a takeoff and a landing at least");

  // Replaces the mission with items[0, count): every item checked first (and a takeoff only as the
  // first item, a landing only as the last); a refused mission leaves the old one in place.
  Result set(const MissionItem* items, size_t count);
  void clear();

  size_t count() const { return count_; }
  bool valid() const { return count_ > 0; }
  // Copies item `index` to *out; refused past the end.
  Result item(size_t index, MissionItem* out) const;
  const MissionItem& operator[](size_t index) const { return items_[index < count_ ? index : 0]; }
  // Changes with every set() and clear(): a new mission restarts from its first item.
  uint32_t generation() const { return generation_; }

 private:
  MissionItem items_[kMaxItems]{};
  size_t count_{0};
  uint32_t generation_{0};
};

}  // namespace fullact
