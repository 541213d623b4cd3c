# Scenario 2 (paper section 5, Fig. 1): zero-tilt contact with a wall. Approach the wall at x = 3 m,
# push against it with a setpoint 0.3 m behind its surface, hold the contact, then leave.
# Expected: roll and pitch stay near zero throughout; the contact force is rejected by lateral thrust
# alone and the vehicle returns to its setpoint after leaving.
name: wall_contact
description: Zero-tilt approach, push, hold and leave a wall at x = 3 m
airframe: ../../airframes/paper_hexa.params
duration_s: 32
seed: 2
initial:
  position: [0, 0, -2]
  yaw_deg: 0
  in_air: true
parameters:
  FA_ATT_MODE: 2          # zero-tilt
walls:
  - point: [3, 0, 0]      # a vertical wall through x = 3 m ...
    normal: [-1, 0, 0]    # ... facing -x, toward the vehicle
    stiffness_npm: 2000
    damping_nspm: 100
    friction: 0.3
waypoints:
  acceptance_m: 0.15
  hold_s: 3
  points:
    - [2.0, 0, -2, 0]                          # approach, stop 1 m short
    - {at: [3.3, 0, -2, 0], timeout_s: 12}     # push: 0.3 m behind the surface, never reached
    - {at: [1.5, 0, -2, 0], hold_s: 6}         # leave and settle
