#include "fullact/flight_controller/FlightController.hpp"

#include <cstring>

#include "fullact/control_allocation/AirframeGeometry.hpp"
#include "fullact/control_allocation/AttainableThrust.hpp"

namespace fullact {

const char* toString(FlightState s) {
  switch (s) {
    case FlightState::Disarmed:
      return "disarmed";
    case FlightState::Armed:
      return "armed";
    case FlightState::Takeoff:
      return "takeoff";
    case FlightState::Flying:
      return "flying";
    case FlightState::Landing:
      return "landing";
  }
  return "unknown";
}

namespace {

uint32_t periodUs(float hz) { return static_cast<uint32_t>(1.0e6f / hz + 0.5f); }

// First-order low-pass coefficient for a cutoff [Hz] at step dt; a cutoff of 0 disables the filter.
float lowPassAlpha(float cutoff_hz, float dt) {
  if (!(cutoff_hz > 0.f)) {
    return 1.f;
  }
  const float rc = 1.f / (2.f * kPi * cutoff_hz);
  return dt / (dt + rc);
}

bool isGeometryParam(const char* name) {
  return std::strncmp(name, "CA_ROTOR", 8) == 0 || std::strcmp(name, "CA_R_REV") == 0;
}

// Sum of the change counters of every geometry parameter: changes whenever one of them does.
uint32_t geometryGeneration(const ParameterStore& p) {
  uint32_t g = 0;
  for (size_t i = 0; i < kParamCount; ++i) {
    if (isGeometryParam(kParamMeta[i].name)) {
      g += p.generation(static_cast<ParamId>(i));
    }
  }
  return g;
}

bool unitQuat(const Quat& q) { return isFinite(q) && std::fabs(q.norm() - 1.f) < 1e-2f; }

}  // namespace

bool FlightController::Loop::due(uint64_t now, uint32_t tolerance_us, float* dt) {
  if (!started) {
    started = true;
    last_us = now;
    next_us = now + period_us;
    *dt = static_cast<float>(period_us) * 1e-6f;
    return true;
  }
  if (now + tolerance_us < next_us) {
    return false;
  }
  *dt = static_cast<float>(now - last_us) * 1e-6f;
  last_us = now;
  next_us += period_us;
  // Far behind (a pause, or a period change): restart the phase instead of catching up.
  if (next_us + period_us <= now) {
    next_us = now + period_us;
  }
  return true;
}

FlightController::FlightController(const ParameterStore& params) : params_(params) {
  out_.flags = kFcNotInitialized;
}

Result FlightController::init() {
  initialized_ = false;
  const Result r = applyGeometry();
  if (!r) {
    out_.flags = kFcNotInitialized;
    return r;
  }
  geometry_generation_ = geometryGeneration(params_);
  params_seen_ = false;
  applyParameters();
  initialized_ = true;
  disarm();
  return Result::success();
}

Result FlightController::applyGeometry() {
  AirframeGeometry geometry;
  Result r = geometryFromParameters(&ParameterStore::lookup,
                                    const_cast<void*>(static_cast<const void*>(&params_)), geometry);
  if (!r) {
    return r;
  }
  Effectiveness eff;
  r = eff.setGeometry(geometry);
  if (!r) {
    return r;
  }
  r = allocator_.setEffectiveness(eff);
  if (!r) {
    return r;
  }
  effectiveness_ = eff;
  r = computeLateralThrustLimit(effectiveness_, geometry_limit_);
  if (!r) {
    geometry_limit_.setConstant(0.f);
  }
  const bool fully = effectiveness_.fullyActuated();
  attitude_generator_.setFullyActuated(fully);
  geometry_pending_ = false;
  return Result::success();
}

void FlightController::noteRefusal(const Result& r) {
  if (!r) {
    out_.flags |= kFcParamRejected;
    out_.param_message = r.message;
  }
}

void FlightController::applyParameters() {
  const ParameterStore& p = params_;
  seen_generation_ = p.generation();
  params_seen_ = true;
  out_.flags &= ~static_cast<uint32_t>(kFcParamRejected);
  out_.param_message = "";
  auto f = [&p](ParamId id) { return p.getFloat(id); };

  // Loop rates.
  pos_loop_.period_us = periodUs(f(ParamId::FA_POS_LOOP_HZ));
  att_loop_.period_us = periodUs(f(ParamId::FA_ATT_LOOP_HZ));
  rate_loop_.period_us = periodUs(f(ParamId::FA_RATE_LOOP_HZ));
  rate_tolerance_us_ = rate_loop_.period_us / 2;

  // Position control.
  const float xy_p = f(ParamId::MPC_XY_P);
  noteRefusal(position_control_.setPositionGains(Vec3(xy_p, xy_p, f(ParamId::MPC_Z_P))));
  const float vxy_p = f(ParamId::MPC_XY_VEL_P_ACC);
  const float vxy_i = f(ParamId::MPC_XY_VEL_I_ACC);
  const float vxy_d = f(ParamId::MPC_XY_VEL_D_ACC);
  noteRefusal(position_control_.setVelocityGains(
      Vec3(vxy_p, vxy_p, f(ParamId::MPC_Z_VEL_P_ACC)), Vec3(vxy_i, vxy_i, f(ParamId::MPC_Z_VEL_I_ACC)),
      Vec3(vxy_d, vxy_d, f(ParamId::MPC_Z_VEL_D_ACC))));
  noteRefusal(position_control_.setVelocityLimits(
      f(ParamId::MPC_XY_VEL_MAX), f(ParamId::MPC_Z_VEL_MAX_UP), f(ParamId::MPC_Z_VEL_MAX_DN)));
  // Thrust limits and hover thrust constrain each other: if the limits do not fit the old hover
  // thrust, set the hover thrust first and retry.
  const float thr_min = f(ParamId::MPC_THR_MIN);
  const float thr_max = f(ParamId::MPC_THR_MAX);
  const float hover = f(ParamId::MPC_THR_HOVER);
  Result lim = position_control_.setThrustLimits(thr_min, thr_max);
  const Result hov = position_control_.setHoverThrust(hover);
  if (!lim) {
    lim = position_control_.setThrustLimits(thr_min, thr_max);
  }
  noteRefusal(lim);
  noteRefusal(hov);
  noteRefusal(position_control_.setHorizontalThrustMargin(f(ParamId::MPC_THR_XY_MARG)));
  noteRefusal(position_control_.setTiltLimit(deg2rad(f(ParamId::MPC_TILTMAX_AIR))));
  veld_cutoff_hz_ = f(ParamId::MPC_VELD_LP);
  dgyro_cutoff_hz_ = f(ParamId::IMU_DGYRO_CUTOFF);

  takeoff_speed_ = f(ParamId::MPC_TKO_SPEED);
  takeoff_vel_start_ =
      f(ParamId::MPC_Z_VEL_P_ACC) > 0.f ? kGravity / f(ParamId::MPC_Z_VEL_P_ACC) : 0.f;
  takeoff_ramp_s_ = f(ParamId::MPC_TKO_RAMP_T);
  takeoff_alt_ = f(ParamId::MIS_TAKEOFF_ALT);
  land_speed_ = f(ParamId::MPC_LAND_SPEED);
  disarm_land_s_ = f(ParamId::COM_DISARM_LAND);

  // Setpoint generators.
  AttitudeSetpointParams ap = attitude_generator_.params();
  ap.strategy = static_cast<AttitudeStrategy>(p.getInt(ParamId::FA_ATT_MODE));
  ap.tilt_angle = deg2rad(f(ParamId::FA_TILT_ANG));
  ap.tilt_direction = deg2rad(f(ParamId::FA_TILT_DIR));
  ap.roll = deg2rad(f(ParamId::FA_ROLL));
  ap.pitch = deg2rad(f(ParamId::FA_PITCH));
  ap.switch_rate = deg2rad(f(ParamId::FA_SW_RATE));
  noteRefusal(attitude_generator_.setParams(ap));
  ThrustSetpointParams tp = thrust_generator_.params();
  tp.strategy = static_cast<ThrustStrategy>(p.getInt(ParamId::FA_THR_MODE));
  tp.projection = static_cast<ProjectionAxes>(p.getInt(ParamId::FA_PROJ_AXES));
  tp.hover_thrust = position_control_.hoverThrust();
  noteRefusal(thrust_generator_.setParams(tp));

  // Lateral thrust limit: a constant when FA_LAT_MAX >= 0, else the table from the geometry.
  const float lat_max = f(ParamId::FA_LAT_MAX);
  if (lat_max >= 0.f) {
    noteRefusal(constant_limit_.setConstant(lat_max));
    active_limit_ = &constant_limit_;
  } else {
    active_limit_ = &geometry_limit_;
  }
  attitude_generator_.setLateralLimit(active_limit_);
  thrust_generator_.setLateralLimit(active_limit_);

  // Attitude control.
  noteRefusal(attitude_control_.setProportionalGain(
      Vec3(f(ParamId::MC_ROLL_P), f(ParamId::MC_PITCH_P), f(ParamId::MC_YAW_P)),
      f(ParamId::MC_YAW_WEIGHT)));
  noteRefusal(attitude_control_.setRateLimit(Vec3(deg2rad(f(ParamId::MC_ROLLRATE_MAX)),
                                                  deg2rad(f(ParamId::MC_PITCHRATE_MAX)),
                                                  deg2rad(f(ParamId::MC_YAWRATE_MAX)))));

  // Rate control, PX4's K form: K multiplies P, I and D.
  const Vec3 k(f(ParamId::MC_ROLLRATE_K), f(ParamId::MC_PITCHRATE_K), f(ParamId::MC_YAWRATE_K));
  noteRefusal(rate_control_.setPidGains(
      k.cwiseProduct(Vec3(f(ParamId::MC_ROLLRATE_P), f(ParamId::MC_PITCHRATE_P), f(ParamId::MC_YAWRATE_P))),
      k.cwiseProduct(Vec3(f(ParamId::MC_ROLLRATE_I), f(ParamId::MC_PITCHRATE_I), f(ParamId::MC_YAWRATE_I))),
      k.cwiseProduct(Vec3(f(ParamId::MC_ROLLRATE_D), f(ParamId::MC_PITCHRATE_D), f(ParamId::MC_YAWRATE_D)))));
  noteRefusal(rate_control_.setFeedForwardGain(
      Vec3(f(ParamId::MC_ROLLRATE_FF), f(ParamId::MC_PITCHRATE_FF), f(ParamId::MC_YAWRATE_FF))));
  noteRefusal(rate_control_.setIntegratorLimit(
      Vec3(f(ParamId::MC_RR_INT_LIM), f(ParamId::MC_PR_INT_LIM), f(ParamId::MC_YR_INT_LIM))));

  // Allocation.
  noteRefusal(allocator_.setMethod(p.getInt(ParamId::CA_METHOD)));
  noteRefusal(allocator_.setPriority(p.getInt(ParamId::CA_PRIO)));

  // Geometry: recomputed only on the ground (it solves many LPs), else deferred to the next disarm.
  const uint32_t gg = geometryGeneration(p);
  if (gg != geometry_generation_) {
    geometry_generation_ = gg;
    if (flight_state_ == FlightState::Disarmed) {
      noteRefusal(applyGeometry());
    } else {
      geometry_pending_ = true;
    }
  }
}

Result FlightController::arm() {
  if (!initialized_) {
    return Result::failure("arm refused: flight controller not initialized");
  }
  if (flight_state_ != FlightState::Disarmed) {
    return Result::failure("arm refused: already armed");
  }
  resetControllers();
  flight_state_ = FlightState::Armed;
  return Result::success();
}

void FlightController::disarm() {
  flight_state_ = FlightState::Disarmed;
  resetControllers();
  if (geometry_pending_ && initialized_) {
    noteRefusal(applyGeometry());
  }
  idleOutput(true);
}

Result FlightController::takeoff() {
  if (flight_state_ != FlightState::Armed) {
    return Result::failure("takeoff refused: not armed on the ground");
  }
  flight_state_ = FlightState::Takeoff;
  takeoff_time_ = 0.f;
  have_user_setpoint_ = false;
  // The hold point is set from the state at the next update (see update()).
  hold_position_ = Vec3(kNaN, kNaN, kNaN);
  return Result::success();
}

Result FlightController::land() {
  if (flight_state_ != FlightState::Takeoff && flight_state_ != FlightState::Flying) {
    return Result::failure("land refused: not in the air");
  }
  flight_state_ = FlightState::Landing;
  landed_time_ = 0.f;
  hold_position_ = Vec3(kNaN, kNaN, kNaN);
  return Result::success();
}

Result FlightController::startInAir(const VehicleState& state) {
  if (flight_state_ != FlightState::Armed) {
    return Result::failure("start in air refused: not armed");
  }
  if (!isFinite(state.position) || !isFinite(state.velocity) || !unitQuat(state.attitude) ||
      !isFinite(state.body_rates)) {
    return Result::failure("start in air refused: state not finite");
  }
  flight_state_ = FlightState::Flying;
  have_user_setpoint_ = false;
  hold_position_ = state.position;
  hold_yaw_ = eulerFromQuat(state.attitude).z();
  return Result::success();
}

void FlightController::setSetpoint(const TrajectorySetpoint& setpoint) {
  user_setpoint_ = setpoint;
  have_user_setpoint_ = true;
}

void FlightController::resetControllers() {
  position_control_.resetIntegral();
  rate_control_.resetIntegral();
  attitude_generator_.reset();
  thrust_generator_.reset();
  pos_loop_.started = false;
  att_loop_.started = false;
  rate_loop_.started = false;
  have_prev_ = false;
  accel_filtered_.setZero();
  ang_accel_filtered_.setZero();
  thrust_ned_.setZero();
  thrust_body_sp_.setZero();
  rate_sp_.setZero();
  attitude_ready_ = false;
  failsafe_active_ = false;
  rate_control_.setSaturationStatus(TorqueSaturation{});
}

void FlightController::idleOutput(bool rotors_off) {
  const int n = effectiveness_.valid() ? effectiveness_.rotorCount() : 0;
  out_.u.fill(0.f);
  out_.count = n;
  for (int i = 0; i < n; ++i) {
    // Armed on the ground: unidirectional rotors idle at their minimum, reversible ones stopped.
    out_.u[static_cast<size_t>(i)] = rotors_off ? 0.f : effectiveness_.uMin()(i) > 0.f
                                                              ? effectiveness_.uMin()(i)
                                                              : 0.f;
  }
  out_.torque_sp.setZero();
  out_.rate_sp.setZero();
  out_.thrust_ned.setZero();
  out_.torque_achieved.setZero();
  out_.thrust_achieved.setZero();
  out_.saturation_positive.fill(false);
  out_.saturation_negative.fill(false);
}

TrajectorySetpoint FlightController::activeSetpoint(const VehicleState& state, float yaw_now,
                                                    float dt) {
  TrajectorySetpoint sp;
  switch (flight_state_) {
    case FlightState::Takeoff: {
      if (!isFinite(hold_position_)) {
        hold_position_ = Vec3(state.position.x(), state.position.y(), state.position.z() - takeoff_alt_);
        hold_yaw_ = yaw_now;
      }
      takeoff_time_ += dt;
      sp.position = Vec3(hold_position_.x(), hold_position_.y(), kNaN);
      // Smooth takeoff: the climb-rate setpoint ramps over MPC_TKO_RAMP_T from a descent rate whose
      // velocity P term cancels gravity (thrust at its minimum) to MPC_TKO_SPEED, so the thrust rises
      // from idle instead of stepping to hover.
      const float ramp = takeoff_ramp_s_ > 0.f ? clampf(takeoff_time_ / takeoff_ramp_s_, 0.f, 1.f) : 1.f;
      sp.velocity = Vec3(kNaN, kNaN, takeoff_vel_start_ + (-takeoff_speed_ - takeoff_vel_start_) * ramp);
      sp.yaw = hold_yaw_;
      if (state.position.z() <= hold_position_.z() + 0.05f) {
        flight_state_ = FlightState::Flying;
        sp.position = hold_position_;
        sp.velocity = Vec3(kNaN, kNaN, kNaN);
      }
      break;
    }
    case FlightState::Landing: {
      if (!isFinite(hold_position_)) {
        hold_position_ = state.position;
        hold_yaw_ = yaw_now;
      }
      sp.position = Vec3(hold_position_.x(), hold_position_.y(), kNaN);
      sp.velocity = Vec3(kNaN, kNaN, land_speed_);
      sp.yaw = hold_yaw_;
      break;
    }
    case FlightState::Flying:
    default:
      if (have_user_setpoint_) {
        sp = user_setpoint_;
      } else {
        sp.position = hold_position_;
        sp.yaw = hold_yaw_;
      }
      break;
  }
  return sp;
}

void FlightController::runPosition(float dt, const VehicleState& state) {
  PositionControlStates s;
  s.position = state.position;
  s.velocity = state.velocity;
  s.acceleration = accel_filtered_;
  s.yaw = eulerFromQuat(state.attitude).z();
  position_control_.setState(s);
  const TrajectorySetpoint sp = activeSetpoint(state, s.yaw, dt);
  position_control_.setInputSetpoint(sp);
  bool ok = position_control_.update(dt);
  failsafe_active_ = false;
  if (!ok) {
    // PX4-style failsafe: stop where a velocity estimate exists, else just balance gravity.
    TrajectorySetpoint fs;
    for (int i = 0; i < 3; ++i) {
      if (std::isfinite(state.velocity(i))) {
        fs.velocity(i) = 0.f;
      } else {
        fs.acceleration(i) = 0.f;
      }
    }
    if (fs.velocity.head<2>().hasNaN()) {
      fs.velocity.x() = kNaN;
      fs.velocity.y() = kNaN;
      fs.acceleration.x() = 0.f;
      fs.acceleration.y() = 0.f;
    }
    fs.yaw = sp.yaw;
    position_control_.setInputSetpoint(fs);
    ok = position_control_.update(dt);
    failsafe_active_ = true;
  }
  thrust_ned_ = position_control_.thrustSetpoint();
  yaw_sp_ = position_control_.yawSetpoint();
  yawspeed_sp_ = position_control_.yawspeedSetpoint();
  if (!std::isfinite(yaw_sp_)) {
    yaw_sp_ = 0.f;
  }
  pose_sp_ = (flight_state_ == FlightState::Flying && have_user_setpoint_ && sp.hasAttitude())
                 ? Quat(sp.attitude.normalized())
                 : quatFromYaw(yaw_sp_);
  out_.velocity_sp = position_control_.velocitySetpoint();
  out_.acceleration_sp = position_control_.accelerationSetpoint();
  out_.yaw_sp = yaw_sp_;
}

void FlightController::runAttitude(float dt, const VehicleState& state) {
  AttitudeSetpointInput in;
  in.thrust_ned = thrust_ned_;
  in.yaw = yaw_sp_;
  in.q_current = state.attitude;
  in.q_pose = pose_sp_;
  in.dt = dt;
  out_.attitude_sp = attitude_generator_.update(in);
  // Re-projected at this rate with the freshest attitude (the reference fork did it at position
  // rate only).
  out_.thrust_sp = thrust_generator_.update(thrust_ned_, out_.attitude_sp.q, state.attitude);
  thrust_body_sp_ = out_.thrust_sp.thrust_body;
  attitude_control_.setAttitudeSetpoint(out_.attitude_sp.q, yawspeed_sp_);
  rate_sp_ = attitude_control_.update(state.attitude);
  attitude_ready_ = true;
}

void FlightController::runRate(float dt, const VehicleState& state) {
  // Angular acceleration estimate for the D term.
  if (have_prev_ && dt > 0.f) {
    const Vec3 raw = (state.body_rates - prev_rates_) / dt;
    ang_accel_filtered_ += lowPassAlpha(dgyro_cutoff_hz_, dt) * (raw - ang_accel_filtered_);
  }
  prev_rates_ = state.body_rates;
  const Vec3 torque = rate_control_.update(state.body_rates, rate_sp_, ang_accel_filtered_, dt, false);
  const AllocationOutput a = allocator_.allocate(torque, thrust_body_sp_);
  // What the rotors will really push horizontally, for the position controller's anti-windup.
  const Vec3 produced_ned = state.attitude * a.thrust_achieved;
  position_control_.setProducedHorizontalThrust(produced_ned.head<2>());
  TorqueSaturation sat;
  for (int i = 0; i < 3; ++i) {
    if (a.saturation_positive[static_cast<size_t>(i)]) sat.positive |= static_cast<uint8_t>(1u << i);
    if (a.saturation_negative[static_cast<size_t>(i)]) sat.negative |= static_cast<uint8_t>(1u << i);
  }
  rate_control_.setSaturationStatus(sat);
  out_.u = a.u;
  out_.count = a.count;
  out_.torque_sp = torque;
  out_.rate_sp = rate_sp_;
  out_.torque_achieved = a.torque_achieved;
  out_.thrust_achieved = a.thrust_achieved;
  out_.saturation_positive = a.saturation_positive;
  out_.saturation_negative = a.saturation_negative;
}

void FlightController::detectLanding(float dt, const VehicleState& state) {
  // On the ground the descent stops while the controller keeps asking for it, so the vertical
  // integrator winds the thrust well below hover.
  const bool still = std::fabs(state.velocity.z()) < 0.1f && state.velocity.head<2>().norm() < 0.3f;
  const bool low_thrust = -thrust_ned_.z() < 0.6f * position_control_.hoverThrust();
  landed_time_ = (still && low_thrust) ? landed_time_ + dt : 0.f;
  if (landed_time_ > 0.f && landed_time_ >= disarm_land_s_) {
    disarm();
  }
}

const FlightControllerOutput& FlightController::update(uint64_t time_us, const VehicleState& state) {
  if (!params_seen_ || params_.generation() != seen_generation_) {
    applyParameters();
  }
  uint32_t flags = out_.flags & static_cast<uint32_t>(kFcParamRejected);
  if (!initialized_) flags |= kFcNotInitialized;
  if (effectiveness_.valid() && !effectiveness_.fullyActuated()) flags |= kFcUnderactuated;
  if (geometry_pending_) flags |= kFcGeometryPending;
  out_.state = flight_state_;

  if (!initialized_ || flight_state_ == FlightState::Disarmed) {
    idleOutput(true);
    out_.flags = flags;
    return out_;
  }
  if (!unitQuat(state.attitude) || !state.body_rates.allFinite()) {
    // Nothing sensible can be computed: hold the last commands.
    out_.flags = flags | kFcStateInvalid;
    return out_;
  }
  if (flight_state_ == FlightState::Armed) {
    idleOutput(false);
    out_.flags = flags;
    prev_velocity_ = state.velocity;
    prev_rates_ = state.body_rates;
    return out_;
  }

  float dt_rate = 0.f;
  if (!rate_loop_.due(time_us, rate_tolerance_us_, &dt_rate)) {
    out_.flags = flags;
    return out_;
  }
  flags |= kFcRanRate;
  // Velocity derivative for the position D term, at the rate-loop rate.
  if (have_prev_ && dt_rate > 0.f && state.velocity.allFinite()) {
    const Vec3 raw = (state.velocity - prev_velocity_) / dt_rate;
    accel_filtered_ += lowPassAlpha(veld_cutoff_hz_, dt_rate) * (raw - accel_filtered_);
  }
  if (state.velocity.allFinite()) {
    prev_velocity_ = state.velocity;
  }

  float dt = 0.f;
  if (pos_loop_.due(time_us, rate_tolerance_us_, &dt)) {
    runPosition(dt, state);
    flags |= kFcRanPosition;
    if (failsafe_active_) flags |= kFcSetpointInvalid;
    if (flight_state_ == FlightState::Landing) {
      detectLanding(dt, state);
      if (flight_state_ == FlightState::Disarmed) {
        out_.state = flight_state_;
        out_.flags = flags;
        return out_;
      }
    }
  } else if (failsafe_active_) {
    flags |= kFcSetpointInvalid;
  }
  if (att_loop_.due(time_us, rate_tolerance_us_, &dt)) {
    runAttitude(dt, state);
    flags |= kFcRanAttitude;
  }
  if (!have_prev_) {
    prev_rates_ = state.body_rates;
    have_prev_ = true;
  }
  runRate(dt_rate, state);
  out_.thrust_ned = thrust_ned_;
  out_.state = flight_state_;
  out_.flags = flags;
  return out_;
}

}  // namespace fullact
