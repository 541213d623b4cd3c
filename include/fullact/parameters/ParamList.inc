// Every parameter definition file, in one place. Included (several times, with different definitions
// of FULLACT_PARAM) by Parameters.hpp to build the id enum, the metadata table and the checks.
// No include guard on purpose. A missing file is a build error, never a silently smaller table.
#include "fullact/parameters/defs/fa.def"
#include "fullact/parameters/defs/mpc.def"
#include "fullact/parameters/defs/mpc_modes.def"
#include "fullact/parameters/defs/nav.def"
#include "fullact/parameters/defs/com.def"
#include "fullact/parameters/defs/mc.def"
#include "fullact/parameters/defs/loop.def"
#include "fullact/parameters/defs/ca.def"
// A board's own parameters (the SITL board's plant model, SIH_*), as PX4 builds one table per board:
// the build sets FULLACT_BOARD_PARAM_DEFS to the board's .def file (a quoted name on the include path
// of the parameters target, public, so every user of the table sees the same ids).
#if defined(FULLACT_BOARD_PARAM_DEFS)
#include FULLACT_BOARD_PARAM_DEFS
#endif
