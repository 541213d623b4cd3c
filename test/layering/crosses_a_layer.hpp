// Fixture for the layering check: a rate_control header that reaches into the allocation.
#include "fullact/common/math.hpp"
#include "fullact/control_allocation/ControlAllocator.hpp"
#include "fullact/rate_control/RateControl.hpp"
