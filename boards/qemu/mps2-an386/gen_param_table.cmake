# Build step: the airframe's QGroundControl .params file into a C++ table of (name, value), so the
# firmware starts with its airframe without parsing text.
#   cmake -DPARAMS=<file.params> -DOUT=<file.cpp> -P gen_param_table.cmake
file(STRINGS ${PARAMS} lines)
set(rows "")
set(count 0)
foreach(l ${lines})
  if(l MATCHES "^[ \t]*#" OR l MATCHES "^[ \t]*$")
    continue()
  endif()
  string(REGEX REPLACE "[ \t]+" ";" f "${l}")
  list(LENGTH f n)
  if(NOT n EQUAL 5)
    message(FATAL_ERROR "${PARAMS}: bad line '${l}'")
  endif()
  list(GET f 2 name)
  list(GET f 3 value)
  if(NOT name MATCHES "^[A-Z][A-Z0-9_]*$" OR NOT value MATCHES "^[-+0-9.eE]+$")
    message(FATAL_ERROR "${PARAMS}: bad name or value in '${l}'")
  endif()
  if(NOT value MATCHES "[.eE]")
    set(value "${value}.0")
  endif()
  string(APPEND rows "    {\"${name}\", ${value}f},\n")
  math(EXPR count "${count} + 1")
endforeach()
get_filename_component(src ${PARAMS} NAME)
file(WRITE ${OUT}.tmp "// Generated at build time from ${src} (gen_param_table.cmake): do not edit.
#include \"airframe_params.hpp\"

namespace board {

const AirframeParam kAirframeParams[] = {
${rows}};
const size_t kAirframeParamCount = ${count};

}  // namespace board
")
configure_file(${OUT}.tmp ${OUT} COPYONLY)
