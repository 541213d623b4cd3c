#include "fullact/lateral_limit/LateralThrustLimit.hpp"

namespace fullact {

namespace {

// Row entry j0 + f of a per-normal-thrust row (0 <= j0 < the last index, f in [0, 1)).
template <typename Row>
float lerpAt(const Row& row, int j0, float f) {
  const auto j = static_cast<size_t>(j0);
  return static_cast<float>(row[j]) * (1.f - f) + static_cast<float>(row[j + 1]) * f;
}

bool validEntry(float v) { return std::isfinite(v) && v >= 0.f; }

// The nearest code of `value` at `step` (value finite, >= 0, and at most kCodeMax steps).
uint16_t encode(float value, float step) {
  return static_cast<uint16_t>(static_cast<uint32_t>(value / step + 0.5f));
}

}  // namespace

Result LateralThrustLimit::setConstant(float lat_max) {
  if (!std::isfinite(lat_max) || lat_max < 0.f) {
    return Result::failure("lateral thrust limit must be finite and >= 0");
  }
  constant_ = lat_max;
  is_table_ = false;
  return Result::success();
}

Result LateralThrustLimit::setTable(const Table& table) {
  float largest = 0.f;
  for (const auto& row : table) {
    for (float v : row) {
      if (!validEntry(v)) {
        return Result::failure("lateral thrust table entries must be finite and >= 0");
      }
      largest = v > largest ? v : largest;
    }
  }
  // A fresh step for this table: every entry rounded once, to half a step.
  step_ = kFirstStep;
  while (largest > step_ * static_cast<float>(kCodeMax)) {
    step_ *= 2.f;
  }
  for (size_t i = 0; i < table.size(); ++i) {
    for (size_t j = 0; j < table[i].size(); ++j) {
      codes_[i][j] = encode(table[i][j], step_);
    }
  }
  useTable();
  return Result::success();
}

void LateralThrustLimit::growStep(float value) {
  int shift = 0;
  float step = step_;
  while (value > step * static_cast<float>(kCodeMax)) {
    step *= 2.f;
    ++shift;
  }
  if (shift == 0) {
    return;
  }
  // Rounded to the nearest multiple of the new step (shift can exceed the code width: all 0).
  for (auto& row : codes_) {
    for (auto& c : row) {
      c = shift >= 16 ? 0 : static_cast<uint16_t>((uint32_t{c} + (1u << (shift - 1))) >> shift);
    }
  }
  step_ = step;
}

Result LateralThrustLimit::setEntry(int direction, int level, float value) {
  if (direction < 0 || direction >= kDirections || level < 0 || level >= kNormalLevels) {
    return Result::failure("lateral thrust table index out of range");
  }
  if (!validEntry(value)) {
    return Result::failure("lateral thrust table entries must be finite and >= 0");
  }
  growStep(value);
  codes_[static_cast<size_t>(direction)][static_cast<size_t>(level)] = encode(value, step_);
  return Result::success();
}

float LateralThrustLimit::entry(int direction, int level) const {
  if (direction < 0 || direction >= kDirections || level < 0 || level >= kNormalLevels) {
    return 0.f;
  }
  return static_cast<float>(codes_[static_cast<size_t>(direction)][static_cast<size_t>(level)]) *
         step_;
}

void LateralThrustLimit::useTable() {
  for (size_t j = 0; j < min_by_level_.size(); ++j) {
    uint16_t m = codes_[0][j];
    for (const auto& row : codes_) {
      m = row[j] < m ? row[j] : m;
    }
    min_by_level_[j] = static_cast<float>(m) * step_;
  }
  is_table_ = true;
}

float LateralThrustLimit::interpolateNormal(int dir_index, float normal_index) const {
  const auto& row = codes_[static_cast<size_t>(dir_index)];
  const int j0 = static_cast<int>(normal_index);
  if (j0 >= kNormalLevels - 1) {
    return static_cast<float>(row[kNormalLevels - 1]);
  }
  return lerpAt(row, j0, normal_index - static_cast<float>(j0));
}

LateralThrustLimit::Direction LateralThrustLimit::locateAngle(float direction) const {
  Direction out;
  if (!std::isfinite(direction)) {
    return out;  // Invalid: 0
  }
  const float step = 2.f * kPi / static_cast<float>(kDirections);
  // An atan2 result, or one minus a heading, needs only one wrap; fmod is for arbitrary angles.
  float d = (direction >= -2.f * kPi && direction <= 2.f * kPi) ? direction
                                                                : std::fmod(direction, 2.f * kPi);
  if (d < 0.f) {
    d += 2.f * kPi;
  }
  float di = d / step;
  int i0 = static_cast<int>(di);
  if (i0 >= kDirections) {  // d rounded up to 2 pi
    i0 = 0;
    di = 0.f;
  }
  out.i0 = i0;
  out.i1 = (i0 + 1) % kDirections;
  out.weight = di - static_cast<float>(i0);
  out.kind = Direction::Kind::Grid;
  return out;
}

float LateralThrustLimit::maxLateral(const Direction& direction, float normal) const {
  if (!is_table_) {
    return constant_;
  }
  if (direction.kind == Direction::Kind::MinOverDirections) {
    return minOverDirections(normal);
  }
  if (direction.kind != Direction::Kind::Grid || !std::isfinite(normal)) {
    return 0.f;
  }
  const float nj =
      clampf(normal, 0.f, kNormalMax) * static_cast<float>(kNormalLevels - 1) / kNormalMax;
  const float fd = direction.weight;
  return step_ * (interpolateNormal(direction.i0, nj) * (1.f - fd) +
                  interpolateNormal(direction.i1, nj) * fd);
}

float LateralThrustLimit::maxLateral(float direction, float normal) const {
  if (!is_table_) {
    return constant_;
  }
  return maxLateral(locateAngle(direction), normal);
}

LateralThrustLimit::Direction LateralThrustLimit::locate(const Vec2& lateral) const {
  if (!is_table_) {
    Direction any;  // (a constant limit has no direction)
    any.kind = Direction::Kind::Grid;
    return any;
  }
  if (!(lateral.squaredNorm() >= 1e-12f)) {  // also catches NaN
    Direction d;
    d.kind = lateral.allFinite() ? Direction::Kind::MinOverDirections : Direction::Kind::Invalid;
    return d;
  }
  return locateAngle(atan2Poly(lateral.y(), lateral.x()));
}

float LateralThrustLimit::maxLateral(const Vec2& lateral, float normal) const {
  if (!is_table_) {
    return constant_;
  }
  return maxLateral(locate(lateral), normal);
}

float LateralThrustLimit::minOverDirections(float normal) const {
  if (!is_table_) {
    return constant_;
  }
  const float nj = clampf(std::isfinite(normal) ? normal : 0.f, 0.f, kNormalMax) *
                   static_cast<float>(kNormalLevels - 1) / kNormalMax;
  const int j0 = static_cast<int>(nj);
  if (j0 >= kNormalLevels - 1) {
    return min_by_level_[kNormalLevels - 1];
  }
  return lerpAt(min_by_level_, j0, nj - static_cast<float>(j0));
}

bool LateralThrustLimit::admitsWith(const Vec3& thrust_body, float limit, float rel_tol) {
  const float normal = -thrust_body.z();
  if (!(normal >= 0.f)) {
    return false;
  }
  return Vec2(thrust_body.x(), thrust_body.y()).norm() <= limit * (1.f + rel_tol) + 1e-7f;
}

bool LateralThrustLimit::admits(const Vec3& thrust_body, float rel_tol) const {
  if (!(-thrust_body.z() >= 0.f)) {
    return false;
  }
  const Vec2 lateral(thrust_body.x(), thrust_body.y());
  return admitsWith(thrust_body, maxLateral(lateral, -thrust_body.z()), rel_tol);
}

float LateralThrustLimit::holdableTilt(float body_direction, float thrust) const {
  if (!std::isfinite(body_direction) || !(thrust > 0.f)) {
    return 0.f;
  }
  // The limit is not monotonic in the normal thrust everywhere, so the first tilt that no longer
  // holds is found by a 1 deg scan and then bisected, not by bisection over the whole range.
  const Direction dir = is_table_ ? locateAngle(body_direction) : Direction{};
  auto holds = [&](float tilt) {
    return thrust * std::sin(tilt) <= maxLateral(dir, thrust * std::cos(tilt));
  };
  const float step = deg2rad(1.f);
  float lo = 0.f;
  while (lo + step <= kPi / 2.f && holds(lo + step)) {
    lo += step;
  }
  if (lo + step > kPi / 2.f) {
    return kPi / 2.f;
  }
  float hi = lo + step;
  for (int i = 0; i < 16; ++i) {
    const float mid = 0.5f * (lo + hi);
    (holds(mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace fullact
