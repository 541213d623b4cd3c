parameter_changes:
  - time_s: 1
    name: SIH_MASS
    value: 2
  - time_s: 2
    name: MPC_THR_HOVER
    value: abc
