// Every parameter definition file, in one place. Included (several times, with different definitions
// of FULLACT_PARAM) by Parameters.hpp to build the id enum, the metadata table and the checks.
// Files owned by other modules are included only if present, so the table builds while they are
// being written. No include guard on purpose.
#if __has_include("fullact/parameters/defs/fa.def")
#include "fullact/parameters/defs/fa.def"
#endif
#include "fullact/parameters/defs/mpc.def"
#include "fullact/parameters/defs/mc.def"
#include "fullact/parameters/defs/loop.def"
#if __has_include("fullact/parameters/defs/ca.def")
#include "fullact/parameters/defs/ca.def"
#endif
#if __has_include("fullact/parameters/defs/sih.def")
#include "fullact/parameters/defs/sih.def"
#endif
