fullact_add_test(test_land_detector SOURCES test_land_detector.cpp MODULES land_detector
                 LABELS control)
