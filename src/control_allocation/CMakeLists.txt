# sources of the control_allocation module
target_sources(fullact PRIVATE
  AirframeGeometry.cpp
  Effectiveness.cpp
  ControlAllocator.cpp
  AttainableThrust.cpp)
