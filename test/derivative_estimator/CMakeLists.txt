fullact_add_test(test_derivative_estimator SOURCES test_derivative_estimator.cpp
                 MODULES derivative_estimator LABELS control)
