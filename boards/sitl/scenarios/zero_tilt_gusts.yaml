# Scenario 4 (paper section 5, Fig. 8): zero-tilt in winds and gusts while flying around a square and
# turning aggressively. Expected: roll and pitch stay close to zero while the yaw swings.
name: zero_tilt_gusts
description: Zero-tilt around a 4 m square with 90-180 deg yaw changes in gusty wind
airframe: ../../airframes/paper_hexa.params
duration_s: 45
seed: 4
initial:
  position: [0, 0, -3]
  yaw_deg: 0
  in_air: true
parameters:
  FA_ATT_MODE: 2          # zero-tilt
  MPC_XY_VEL_MAX: 2       # moderate speed: the lateral thrust stays within its limit
wind:
  steady_mps: [2, 1, 0]
  turbulence_mps: 1.0
  turbulence_scale_m: 30
  gusts:
    - {start_s: 8, duration_s: 1.5, peak_mps: [3, 0, 0]}
    - {start_s: 19, duration_s: 2.0, peak_mps: [0, -3, 0]}
    - {start_s: 30, duration_s: 1.0, peak_mps: [-2, 2, 0]}
waypoints:
  acceptance_m: 0.4
  hold_s: 2
  points:
    - [4, 0, -3, 90]
    - [4, 4, -3, -90]
    - [0, 4, -3, 180]
    - [0, 0, -3, 0]
    - [4, 4, -3, 135]
    - [0, 0, -3, -45]
