failures:
  - rotor: 40
    time_s: 1
