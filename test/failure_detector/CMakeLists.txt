fullact_add_test(test_failure_detector SOURCES test_failure_detector.cpp MODULES failure_detector
                 LABELS control)
