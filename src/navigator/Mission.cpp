#include "fullact/navigator/Mission.hpp"

namespace fullact {

namespace {
constexpr float kMaxCoordinate = 1e5f;  // [m]: beyond this float loses centimetres

bool coordinate(float v) { return std::isfinite(v) && std::fabs(v) <= kMaxCoordinate; }
}  // namespace

Result validateMissionItem(const MissionItem& item) {
  if (!std::isnan(item.yaw) && !std::isfinite(item.yaw)) {
    return Result::failure("mission item refused: yaw must be finite or NaN");
  }
  if (!(item.hold_time >= 0.f) || !std::isfinite(item.hold_time)) {
    return Result::failure("mission item refused: hold time must be finite and >= 0");
  }
  if (!std::isnan(item.acceptance_radius) && !std::isfinite(item.acceptance_radius)) {
    return Result::failure("mission item refused: acceptance radius must be finite or NaN");
  }
  switch (item.command) {
    case NavCommand::Waypoint:
      if (!coordinate(item.position.x()) || !coordinate(item.position.y()) ||
          !coordinate(item.position.z())) {
        return Result::failure("mission item refused: a waypoint needs a finite position");
      }
      return Result::success();
    case NavCommand::Takeoff:
      if (!coordinate(item.position.z())) {
        return Result::failure("mission item refused: a takeoff needs a finite altitude (z)");
      }
      return Result::success();
    case NavCommand::Land: {
      const bool x = std::isnan(item.position.x());
      const bool y = std::isnan(item.position.y());
      if (x != y || (!x && (!coordinate(item.position.x()) || !coordinate(item.position.y())))) {
        return Result::failure("mission item refused: a landing needs finite x and y, or both NaN");
      }
      return Result::success();
    }
    default: break;
  }
  return Result::failure("mission item refused: command not supported");
}

Result Mission::set(const MissionItem* items, size_t count) {
  if (count > kMaxItems) {
    return Result::failure("mission refused: more than 64 items");
  }
  if (count > 0 && items == nullptr) {
    return Result::failure("mission refused: no items");
  }
  for (size_t i = 0; i < count; ++i) {
    const Result r = validateMissionItem(items[i]);
    if (!r) {
      return r;
    }
    if (items[i].command == NavCommand::Takeoff && i != 0) {
      return Result::failure("mission refused: a takeoff must be the first item");
    }
    if (items[i].command == NavCommand::Land && i + 1 != count) {
      return Result::failure("mission refused: a landing must be the last item");
    }
  }
  for (size_t i = 0; i < count; ++i) {
    items_[i] = items[i];
  }
  count_ = count;
  ++generation_;
  return Result::success();
}

void Mission::clear() {
  count_ = 0;
  ++generation_;
}

Result Mission::item(size_t index, MissionItem* out) const {
  if (index >= count_ || out == nullptr) {
    return Result::failure("mission item refused: index past the end");
  }
  *out = items_[index];
  return Result::success();
}

}  // namespace fullact
