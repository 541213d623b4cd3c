# Scenario 3 (paper section 5, Fig. 9): fixed-tilt at 7.5 deg against a strong gusty wind while the
# yaw changes aggressively. Expected: the tilt stays locked near 7.5 deg in its direction; roll and
# pitch change with the yaw (the tilt direction is fixed in the inertial frame).
name: fixed_tilt_gusts
description: Fixed-tilt 7.5 deg into a strong gusty wind with aggressive yaw changes
airframe: ../../airframes/paper_hexa.params
duration_s: 40
seed: 3
initial:
  position: [0, 0, -3]
  yaw_deg: 0
  in_air: true
parameters:
  FA_ATT_MODE: 3          # fixed-tilt
  FA_TILT_ANG: 7.5
  FA_TILT_DIR: 180        # lean the thrust toward -x, into the wind that blows toward +x
wind:
  steady_mps: [7, 0, 0]   # air moving toward North (+x)
  turbulence_mps: 1.5     # Dryden
  turbulence_scale_m: 40
  gusts:
    - {start_s: 6, duration_s: 2.0, peak_mps: [4, 1, 0]}
    - {start_s: 14, duration_s: 1.5, peak_mps: [5, -2, 0]}
    - {start_s: 23, duration_s: 2.5, peak_mps: [3, 3, 0]}
    - {start_s: 31, duration_s: 1.0, peak_mps: [6, 0, 0]}
waypoints:
  acceptance_m: 0.5
  hold_s: 4
  points:
    - [0, 0, -3, 0]
    - [0, 0, -3, 120]
    - [1, 0, -3, -120]
    - [1, 1, -3, 60]
    - [0, 1, -3, -90]
    - [0, 0, -3, 180]
    - [0, 0, -3, 0]
