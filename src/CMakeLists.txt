# The library's modules, one static library each, in the order the data flows through the loop
# (docs/design.md, "The loop"). fullact_add_module(<name> SOURCES ... DEPENDS <modules>) builds
# fullact_<name> (alias fullact::<name>) from src/<name> with include/fullact/<name> as its public
# headers, links the modules it DEPENDS on, and checks at configure time that the module's files
# include no other module's headers than those: a layer crossed without a declared dependency stops
# the build with the file and the include named.
include(${PROJECT_SOURCE_DIR}/cmake/FullactLayering.cmake)
set(FULLACT_MODULES "")

add_library(fullact_common INTERFACE)
add_library(fullact::common ALIAS fullact_common)
set_target_properties(fullact_common PROPERTIES EXPORT_NAME common)
target_include_directories(fullact_common INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(fullact_common INTERFACE Eigen3::Eigen)
target_compile_features(fullact_common INTERFACE cxx_std_17)
list(APPEND FULLACT_MODULES fullact_common)

function(fullact_add_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPENDS" ${ARGN})
  set(target fullact_${name})
  add_library(${target} STATIC ${M_SOURCES})
  add_library(fullact::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  set(deps fullact_common)
  foreach(d ${M_DEPENDS})
    list(APPEND deps fullact_${d})
  endforeach()
  target_link_libraries(${target} PUBLIC ${deps})
  target_compile_options(${target} PRIVATE ${FULLACT_LIBRARY_OPTIONS})

  file(GLOB files ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.[ch]pp
       ${PROJECT_SOURCE_DIR}/include/fullact/${name}/*.hpp
       ${PROJECT_SOURCE_DIR}/include/fullact/${name}/*/*.hpp)
  fullact_check_layering(${name} "${M_DEPENDS}" "${files}")
  set(FULLACT_MODULES ${FULLACT_MODULES} ${target} PARENT_SCOPE)
endfunction()

fullact_add_module(parameters SOURCES parameters/Parameters.cpp parameters/ParamsTextWriter.cpp)
if(FULLACT_BOARD_PARAM_FILE)
  target_include_directories(fullact_parameters PUBLIC
    $<BUILD_INTERFACE:${FULLACT_BOARD_PARAM_DIR}>
    $<INSTALL_INTERFACE:include/fullact/board>)
  target_compile_definitions(fullact_parameters PUBLIC
    FULLACT_BOARD_PARAM_DEFS="${FULLACT_BOARD_PARAM_FILE}")
endif()
fullact_add_module(lateral_limit SOURCES lateral_limit/LateralThrustLimit.cpp)
fullact_add_module(position_control
  SOURCES position_control/PositionControl.cpp position_control/PositionControlConfig.cpp
          position_control/PushLimit.cpp
  DEPENDS parameters)
fullact_add_module(attitude_setpoint
  SOURCES attitude_setpoint/AttitudeSetpointGenerator.cpp
          attitude_setpoint/AttitudeSetpointConfig.cpp
  DEPENDS lateral_limit parameters)
fullact_add_module(thrust_setpoint
  SOURCES thrust_setpoint/ThrustSetpointGenerator.cpp thrust_setpoint/ThrustSetpointConfig.cpp
  DEPENDS lateral_limit parameters)
fullact_add_module(attitude_control
  SOURCES attitude_control/AttitudeControl.cpp attitude_control/AttitudeControlConfig.cpp
  DEPENDS parameters)
fullact_add_module(rate_control
  SOURCES rate_control/RateControl.cpp rate_control/RateControlConfig.cpp
  DEPENDS parameters)
fullact_add_module(control_allocation
  SOURCES control_allocation/AirframeGeometry.cpp control_allocation/Effectiveness.cpp
          control_allocation/ControlAllocator.cpp control_allocation/AttainableThrust.cpp
          control_allocation/ControlAllocationConfig.cpp
          control_allocation/ActuatorEffectivenessRotors.cpp
          control_allocation/ZeroTorqueThrust.cpp
  DEPENDS lateral_limit parameters)
fullact_add_module(motion_planning
  SOURCES motion_planning/VelocitySmoothing.cpp motion_planning/PositionSmoothing.cpp
          motion_planning/PositionSmoothingConfig.cpp
  DEPENDS parameters)
fullact_add_module(takeoff SOURCES takeoff/Takeoff.cpp takeoff/TakeoffConfig.cpp
  DEPENDS parameters motion_planning)
fullact_add_module(land_detector
  SOURCES land_detector/LandDetector.cpp land_detector/LandDetectorConfig.cpp
  DEPENDS parameters)
fullact_add_module(derivative_estimator SOURCES derivative_estimator/DerivativeEstimator.cpp)
fullact_add_module(failure_detector
  SOURCES failure_detector/FailureDetector.cpp failure_detector/FailureDetectorConfig.cpp
  DEPENDS parameters)
fullact_add_module(failure_flight
  SOURCES failure_flight/FailureFlight.cpp failure_flight/FailureFlightConfig.cpp
  DEPENDS parameters control_allocation)
fullact_add_module(navigator
  SOURCES navigator/Mission.cpp navigator/Navigator.cpp navigator/NavigatorConfig.cpp
  DEPENDS parameters)
fullact_add_module(flight_tasks
  SOURCES flight_tasks/FlightTask.cpp flight_tasks/FlightTaskManual.cpp
          flight_tasks/FlightTaskAuto.cpp flight_tasks/FlightModeManager.cpp
          flight_tasks/FlightTasksConfig.cpp
  DEPENDS parameters motion_planning takeoff)
fullact_add_module(commander
  SOURCES commander/Commander.cpp commander/CommanderConfig.cpp
  DEPENDS parameters land_detector)
fullact_add_module(flight_controller
  SOURCES flight_controller/FlightController.cpp flight_controller/FlightControllerModes.cpp
          flight_controller/FlightControllerConfig.cpp flight_controller/LoopTimer.cpp
          flight_controller/FlightControllerFailures.cpp
  DEPENDS parameters lateral_limit position_control attitude_setpoint thrust_setpoint
          attitude_control rate_control control_allocation commander derivative_estimator
          failure_detector failure_flight navigator flight_tasks)

set(FULLACT_MODULES ${FULLACT_MODULES} PARENT_SCOPE)
