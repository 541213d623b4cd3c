# fullact_check_layering(<module> <deps> <files>): fails with the file and the include named when a
# file of <module> includes a header of a module that is neither <module> itself, `common`, nor one
# of <deps> (a ;-list). The library's CMake runs it for every module at configure time; the ctest
# layering_check_* runs it in script mode on fixtures.
cmake_policy(SET CMP0057 NEW)  # IN_LIST; in script mode no cmake_minimum_required has set it
function(fullact_check_layering module deps files)
  foreach(f ${files})
    file(STRINGS ${f} includes REGEX "^#include \"fullact/[a-z_]+/")
    foreach(line ${includes})
      string(REGEX REPLACE "^#include \"fullact/([a-z_]+)/.*" "\\1" used "${line}")
      if(NOT used STREQUAL module AND NOT used STREQUAL "common" AND NOT used IN_LIST deps)
        message(FATAL_ERROR "layering: ${f} includes fullact/${used}/ but module '${module}' "
                            "does not depend on '${used}' (src/CMakeLists.txt)")
      endif()
    endforeach()
  endforeach()
endfunction()

# Script mode (ctest): cmake -DMODULE= -DDEPS=a,b -DFILE= -P FullactLayering.cmake
if(CMAKE_SCRIPT_MODE_FILE AND DEFINED FILE)
  string(REPLACE "," ";" dep_list "${DEPS}")
  fullact_check_layering("${MODULE}" "${dep_list}" "${FILE}")
endif()
