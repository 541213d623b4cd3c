# The flight the firmware replay check records (test/firmware): the paper hexarotor pushed beyond
# what it can do, so the allocation saturates for seconds; zero-tilt with rotate-only thrust (the
# lateral demand is not bounded before the allocation), then a strategy switch to full-tilt, then
# rotor 2 loses 20 % of its thrust in the plant (the controller is not told: its allocation works
# against the lost thrust).
name: firmware_replay
description: Saturated lateral push, strategy switch, a rotor failure in the plant
airframe: ../../boards/airframes/paper_hexa.params
duration_s: 6.5
seed: 11
initial:
  position: [0, 0, -3]
  yaw_deg: 0
  in_air: true
parameters:
  FA_ATT_MODE: 2
  FA_THR_MODE: 0
  MPC_XY_VEL_MAX: 15
  MPC_XY_P: 2.0
  MPC_XY_VEL_P_ACC: 5.0
parameter_changes:
  - {time_s: 3.0, name: FA_ATT_MODE, value: 0}
  - {time_s: 3.0, name: FA_THR_MODE, value: 1}
failures:
  - {rotor: 2, time_s: 4.5, efficiency: 0.8}
waypoints:
  acceptance_m: 0.5
  hold_s: 0.5
  points:
    - [15, 8, -5, 30]
    - [0, 0, -3, 0]
