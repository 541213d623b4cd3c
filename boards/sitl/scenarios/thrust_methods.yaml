# Scenario 5 (paper section 4): a lateral demand beyond the lateral thrust limit. Zero-tilt toward a
# far waypoint with aggressive horizontal gains and speed limit, so the horizontal thrust saturates;
# flown with each thrust strategy. Compare the altitude error (Method 1 keeps the vertical thrust) and
# the direction error of the achieved acceleration (Method 2 keeps the direction); rotate-only leaves
# the bound to the allocation.
name: thrust_methods
description: Zero-tilt lateral demand beyond the limit with rotate-only, Method 1 and Method 2
airframe: ../../airframes/paper_hexa.params
duration_s: 20
seed: 5
initial:
  position: [0, 0, -3]
  yaw_deg: 0
  in_air: true
parameters:
  FA_ATT_MODE: 2          # zero-tilt: all horizontal force must come from lateral thrust
  FA_GUARD: 0             # the paper's behaviour: the attitude never gives way, so the thrust
                          # methods alone decide what is left of a demand beyond the limit
  MPC_XY_VEL_MAX: 15
  MPC_XY_P: 2.0
  MPC_XY_VEL_P_ACC: 5.0
waypoints:
  acceptance_m: 0.5
  hold_s: 3
  points:
    - [20, 10, -5, 0]     # climbing while pushing north-east: vertical and lateral demand at once
    - [0, 0, -3, 0]
variants:
  - label: rotate_only
    parameters: {FA_THR_MODE: 0}
  - label: method1
    parameters: {FA_THR_MODE: 1}
  - label: method2
    parameters: {FA_THR_MODE: 2}
