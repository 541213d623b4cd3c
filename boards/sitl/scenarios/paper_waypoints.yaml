# Scenario 1 of the paper (section 5, simulation): two 4-D waypoints from the origin, flown once with
# each attitude strategy. Plots: the path, and roll/pitch/yaw for each strategy (paper Fig. 7).
# Expected: minimum-tilt tilts less than full-tilt, in the same direction; fixed-tilt changes roll and
# pitch when the yaw changes; zero-tilt and fixed-attitude keep roll and pitch independent of the path.
name: paper_waypoints
description: Two waypoints [2, 2, -4, 0 deg] and [2, 6, -3, 30 deg] from the origin, every attitude strategy
airframe: ../../airframes/paper_hexa.params
duration_s: 30
seed: 1
log_rate_hz: 100
initial:
  position: [0, 0, 0]     # "inertial zero with zero attitude"
  yaw_deg: 0
  in_air: true            # the paper starts the flight there, hovering
# Flown as the paper's PX4 flew them: a mission in mission mode (a jerk-limited trajectory to each
# waypoint), not position steps.
mission: true
waypoints:
  acceptance_m: 0.3
  hold_s: 3
  points:
    - [2, 2, -4, 0]       # x, y, z [m, NED], yaw [deg]
    - [2, 6, -3, 30]
# The fixed-tilt and fixed-attitude values live here, not in the variants, so that
# `fullact_sitl --set FA_ATT_MODE=3` (what `make sitl` runs) flies the same as `--variant fixed_tilt`.
parameters:
  FA_TILT_ANG: 5
  FA_TILT_DIR: 45
  FA_ROLL: 3
  FA_PITCH: -3
variants:
  - label: full_tilt
    parameters: {FA_ATT_MODE: 0}
  - label: min_tilt
    parameters: {FA_ATT_MODE: 1}
  - label: zero_tilt
    parameters: {FA_ATT_MODE: 2}
  - label: fixed_tilt
    parameters: {FA_ATT_MODE: 3}
  - label: fixed_attitude
    parameters: {FA_ATT_MODE: 4}
