# tests of the motion_planning module (jerk-limited trajectories)
fullact_add_test(test_velocity_smoothing SOURCES test_velocity_smoothing.cpp
                 MODULES motion_planning LABELS control)
fullact_add_test(test_position_smoothing SOURCES test_position_smoothing.cpp
                 MODULES motion_planning LABELS control)
