# The layering check itself: a file that includes an undeclared module's header stops the build,
# and the same file passes once the dependency is declared.
set(check ${PROJECT_SOURCE_DIR}/cmake/FullactLayering.cmake)
set(fixture ${CMAKE_CURRENT_SOURCE_DIR}/crosses_a_layer.hpp)
add_test(NAME layering_check_refuses_undeclared_include
  COMMAND ${CMAKE_COMMAND} -DMODULE=rate_control -DDEPS=parameters -DFILE=${fixture} -P ${check})
set_tests_properties(layering_check_refuses_undeclared_include PROPERTIES
  PASS_REGULAR_EXPRESSION "crosses_a_layer.hpp includes" LABELS build)
add_test(NAME layering_check_accepts_declared_include
  COMMAND ${CMAKE_COMMAND} -DMODULE=rate_control -DDEPS=parameters,control_allocation
          -DFILE=${fixture} -P ${check})
set_tests_properties(layering_check_accepts_declared_include PROPERTIES LABELS build)
