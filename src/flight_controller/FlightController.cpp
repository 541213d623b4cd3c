#include "fullact/flight_controller/FlightController.hpp"

#include "StrategyCapacity.hpp"

namespace fullact {

namespace {

bool unitQuat(const Quat& q) { return isFinite(q) && std::fabs(q.norm() - 1.f) < 1e-2f; }

// The torque axes the allocation could not produce, as bits for the rate controller's anti-windup.
TorqueSaturation torqueSaturation(const AllocationOutput& a) {
  TorqueSaturation s;
  for (size_t i = 0; i < 3; ++i) {  // roll, pitch, yaw
    const auto bit = static_cast<uint8_t>(1u << i);
    s.positive = static_cast<uint8_t>(s.positive | (a.saturation_positive[i] ? bit : 0u));
    s.negative = static_cast<uint8_t>(s.negative | (a.saturation_negative[i] ? bit : 0u));
  }
  return s;
}

// Keeps the first refusal of a sequence of calls.
void keepFirst(Result& first, const Result& r) {
  if (first && !r) {
    first = r;
  }
}

}  // namespace

FlightController::FlightController(const ParameterStore& params) : params_(params) {
  out_.flags = kFcNotInitialized;
  attitude_generator_.setLateralLimit(&airframe_.lateralLimit());
  thrust_generator_.setLateralLimit(&airframe_.lateralLimit());
}

Result FlightController::checkParameters(const ParameterStore& store) {
  FlightControllerConfig c;
  readParams(store, c);
  return c.validate();
}

Result FlightController::init() {
  initialized_ = false;
  out_.flags = kFcNotInitialized;
  Result r = applyGeometry(true);
  if (r) {
    r = applyParameters();
  }
  if (!r) {
    return r;
  }
  initialized_ = true;
  disarm();
  return Result::success();
}

Result FlightController::applyGeometry(bool in_one_go) {
  // Only init() computes the lateral table in one go; later loads rebuild it a cell per update().
  Result r = in_one_go ? airframe_.load(params_) : airframe_.loadIncremental(params_);
  if (r) {
    r = allocator_.setEffectiveness(airframe_.effectiveness());
  }
  if (r) {
    attitude_generator_.setFullyActuated(effectiveness().fullyActuated());
    attitude_generator_.checkHoverEnvelope(position_control_.params().hover_thrust);
    syncFailureFlight();
    geometry_pending_ = false;
  }
  return r;
}

Result FlightController::applyParameters() {
  seen_generation_ = params_.generation();
  params_seen_ = true;
  FlightControllerConfig c;
  readParams(params_, c);
  Result r = c.validate();
  if (r) {
    ca_priority_ = c.allocation.priority;
    const FlightControllerParams& fc = controller_params_ = c.controller;
    keepFirst(r, pos_loop_.setRate(fc.pos_loop_hz));
    keepFirst(r, att_loop_.setRate(fc.att_loop_hz));
    keepFirst(r, rate_loop_.setRate(fc.rate_loop_hz));
    rate_tolerance_us_ = rate_loop_.periodUs() / 2;
    keepFirst(r, acceleration_.setCutoff(fc.veld_cutoff_hz));
    keepFirst(r, angular_acceleration_.setCutoff(fc.dgyro_cutoff_hz));
    keepFirst(r, position_control_.setParams(c.position));
    keepFirst(r, attitude_generator_.setParams(c.attitude_setpoint));
    keepFirst(r, thrust_generator_.setParams(c.thrust_setpoint));
    keepFirst(r, attitude_control_.setParams(c.attitude));
    keepFirst(r, rate_control_.setParams(c.rate));
    keepFirst(r, allocator_.setParams(c.allocation));
    keepFirst(r, commander_.setParams(c.commander));
    keepFirst(r, failure_detector_.setParams(c.failure_detector));
    keepFirst(r, setFailureFlightParams(c.failure_flight));
    keepFirst(r, navigator_.setParams(c.navigator));
    keepFirst(r, modes_.setParams(c.tasks));
    keepFirst(r, airframe_.setConstantLimit(fc.lat_max));  // >= 0 a constant, else the table
    attitude_generator_.checkHoverEnvelope(c.position.hover_thrust);
  }
  // Geometry: recomputed only on the ground (it solves many LPs), else deferred to the next disarm.
  if (airframe_.geometryChanged(params_)) {
    if (!commander_.armed()) {
      keepFirst(r, applyGeometry(false));
    } else {
      geometry_pending_ = true;
    }
  }
  out_.flags =
      r ? (out_.flags & ~static_cast<uint32_t>(kFcParamRejected)) : (out_.flags | kFcParamRejected);
  out_.param_message = r.message;
  return r;
}

void FlightController::disarm() {
  (void)commander_.disarm(true);
  modes_.deactivate();
  resetControllers();
  if (geometry_pending_ && initialized_) {
    const Result r = applyGeometry(false);
    if (!r) {
      out_.flags |= kFcParamRejected;
      out_.param_message = r.message;
    }
  }
  idleOutput(true);
}

void FlightController::resetControllers() {
  position_control_.resetIntegral();
  rate_control_.resetIntegral();
  attitude_generator_.reset();
  thrust_generator_.reset();
  pos_loop_.restart();
  att_loop_.restart();
  rate_loop_.restart();
  acceleration_.reset();
  angular_acceleration_.reset();
  thrust_ned_.setZero();
  thrust_body_sp_.setZero();
  rate_sp_.setZero();
  failsafe_active_ = false;
  rate_control_.setSaturationStatus(TorqueSaturation{});
}

void FlightController::idleOutput(bool rotors_off) {
  const Effectiveness& eff = effectiveness();
  out_.count = eff.valid() ? eff.rotorCount() : 0;
  out_.u.fill(0.f);
  if (!rotors_off) {
    // Armed on the ground: unidirectional rotors idle at their minimum, reversible ones stopped
    // (unused rotors have a zero minimum).
    Eigen::Map<Effectiveness::RotorVector>(out_.u.data()) = eff.uMin().cwiseMax(0.f);
  }
  out_.torque_sp.setZero();
  out_.rate_sp.setZero();
  out_.thrust_ned.setZero();
  out_.torque_achieved.setZero();
  out_.thrust_achieved.setZero();
  out_.saturation_positive.fill(false);
  out_.saturation_negative.fill(false);
}

void FlightController::runPosition(float dt, const VehicleState& state) {
  PositionControlStates s;
  s.position = state.position;
  s.velocity = state.velocity;
  s.acceleration = acceleration_.value();
  s.yaw = yawFromQuat(state.attitude);
  position_control_.setState(s);
  const PositionSetpointTriplet& targets = navigator_.update(navigatorInput(state, s.yaw));
  if (navigator_.takeoffComplete()) {
    commander_.takeoffComplete();
  }
  const TrajectorySetpoint sp = modes_.update(
      dt, commander_.navState(), targets, FlightTaskState{state.position, state.velocity, s.yaw});
  position_control_.setInputSetpoint(sp);
  // What the strategy can push without tilting for the last demand, if the bounded push asks.
  const StrategyCapacity capacity(attitude_generator_, thrust_ned_, yaw_sp_, pose_sp_);
  failsafe_active_ = !position_control_.update(dt, &capacity);
  if (failsafe_active_) {
    position_control_.setInputSetpoint(failsafeSetpoint(state.velocity, sp.yaw));
    (void)position_control_.update(dt, &capacity);  // refused too: the last thrust is kept
  }
  thrust_ned_ = position_control_.thrustSetpoint();
  yaw_sp_ = position_control_.yawSetpoint();
  yawspeed_sp_ = position_control_.yawspeedSetpoint();
  if (!std::isfinite(yaw_sp_)) yaw_sp_ = 0.f;
  pose_sp_ = sp.hasAttitude() ? Quat(sp.attitude.normalized()) : quatFromYaw(yaw_sp_);
  out_.velocity_sp = position_control_.velocitySetpoint();
  out_.acceleration_sp = position_control_.accelerationSetpoint();
  out_.yaw_sp = yaw_sp_;
}

void FlightController::runAttitude(float dt, const VehicleState& state) {
  AttitudeSetpointInput in;
  in.thrust_ned = thrust_ned_;
  in.thrust_hold_ned = position_control_.holdThrust();
  in.acceleration_ned = acceleration_.value();
  in.yaw = yaw_sp_;
  in.q_current = state.attitude;
  in.q_pose = pose_sp_;
  in.dt = dt;
  out_.attitude_sp = attitude_generator_.update(in);
  // Re-projected at this rate with the freshest attitude (the reference fork did it at position
  // rate only).
  out_.thrust_sp = thrust_generator_.update(thrust_ned_, out_.attitude_sp.q, state.attitude);
  thrust_body_sp_ = out_.thrust_sp.thrust_body;
  if (failure_flight_.active()) flyFailure(state);
  // Anti-windup: only a cut no tilt can undo counts (a prescribed attitude with the guard off held
  // against the lateral limit); every other shortfall is for the integrator to ask past.
  const AttitudeStrategy s = out_.attitude_sp.strategy;
  const bool held = prescribesAttitude(s) && !attitude_generator_.params().guard;
  const Quat& q_proj = thrust_generator_.params().projection == ProjectionAxes::Current
                           ? state.attitude
                           : out_.attitude_sp.q;
  position_control_.setProducedHorizontalThrust(held ? Vec2((q_proj * thrust_body_sp_).head<2>())
                                                     : Vec2(kNaN, kNaN));
  if (!attitude_control_.setAttitudeSetpoint(out_.attitude_sp.q, yawspeed_sp_)) {
    out_.flags |= kFcSetpointInvalid;  // (the generator never emits one: the previous is kept)
  }
  rate_sp_ = attitude_control_.update(state.attitude);
}

void FlightController::runRate(float dt, const VehicleState& state) {
  const Vec3& ang_accel = angular_acceleration_.update(dt, state.body_rates);
  const Vec3 rate_sp = failure_flight_.rateSetpoint(rate_sp_, state.body_rates);
  const Vec3 torque = rate_control_.update(state.body_rates, rate_sp, ang_accel, dt, false);
  const AllocationOutput a = allocator_.allocate(torque, thrust_body_sp_);
  rate_control_.setSaturationStatus(torqueSaturation(a));
  out_.u = a.u;
  out_.count = a.count;
  out_.torque_sp = torque;
  out_.rate_sp = rate_sp_;
  out_.torque_achieved = a.torque_achieved;
  out_.thrust_achieved = a.thrust_achieved;
  out_.saturation_positive = a.saturation_positive;
  out_.saturation_negative = a.saturation_negative;
  out_.allocation_status = a.status;
}

const FlightControllerOutput& FlightController::update(uint64_t time_us,
                                                       const VehicleState& state) {
  if (!params_seen_ || params_.generation() != seen_generation_) {
    (void)applyParameters();  // a refusal is reported through kFcParamRejected
  }
  uint32_t flags = out_.flags & static_cast<uint32_t>(kFcParamRejected);
  if (updateFailures(time_us)) flags |= kFcRotorFailed;
  if (!airframe_.step()) flags |= kFcLimitRebuilding;  // (one LP at most)
  if (!initialized_) flags |= kFcNotInitialized;
  if (effectiveness().valid() && !effectiveness().fullyActuated()) flags |= kFcUnderactuated;
  if (geometry_pending_) flags |= kFcGeometryPending;
  out_.flags = flags;
  updateCommander(time_us, state);
  if (!initialized_ || !commander_.armed()) {
    idleOutput(true);
    publishStatus();
    return out_;
  }
  if (!unitQuat(state.attitude) || !state.body_rates.allFinite()) {
    out_.flags |= kFcStateInvalid;  // nothing sensible can be computed: the last commands held
    return out_;
  }
  if (commander_.landed() && idleOnGround(state)) {
    return out_;
  }
  float dt_rate = 0.f;
  if (!rate_loop_.due(time_us, rate_tolerance_us_, &dt_rate)) {
    return out_;
  }
  out_.flags |= kFcRanRate;
  acceleration_.update(dt_rate, state.velocity);  // at the rate-loop rate, for the position D term

  float dt = 0.f;
  if (pos_loop_.due(time_us, rate_tolerance_us_, &dt)) {
    runPosition(dt, state);
    out_.flags |= kFcRanPosition;
    if (commander_.checkLanded(dt, state.velocity, thrust_ned_.z(), this->state())) {
      disarm();  // (the commander is already disarmed: this resets the controllers)
      publishStatus();
      return out_;
    }
  }
  if (failsafe_active_) out_.flags |= kFcSetpointInvalid;
  if (position_control_.pushLimited()) out_.flags |= kFcPushLimited;
  if (att_loop_.due(time_us, rate_tolerance_us_, &dt)) {
    runAttitude(dt, state);
    out_.flags |= kFcRanAttitude;
  }
  runRate(dt_rate, state);
  if (out_.allocation_status != AllocationStatus::Ok) out_.flags |= kFcAllocationDegraded;
  out_.thrust_ned = thrust_ned_;
  publishStatus();
  return out_;
}

}  // namespace fullact
