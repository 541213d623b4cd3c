# The C++ format check (ctest format_check) and `make format`: clang-format with the tree's
# .clang-format over every C++ file in src/, include/, boards/ and test/.
#   cmake -DSOURCE_DIR=<repo> [-DFIX=ON] [-DCLANG_FORMAT=<exe>] -P cmake/check_format.cmake
# Without FIX it changes nothing and fails listing the files that differ.
if(NOT CLANG_FORMAT)
  find_program(CLANG_FORMAT NAMES clang-format-14 clang-format REQUIRED)
endif()
file(GLOB_RECURSE files
  ${SOURCE_DIR}/src/*.cpp ${SOURCE_DIR}/src/*.hpp ${SOURCE_DIR}/include/*.hpp
  ${SOURCE_DIR}/boards/*.cpp ${SOURCE_DIR}/boards/*.hpp
  ${SOURCE_DIR}/test/*.cpp ${SOURCE_DIR}/test/*.hpp)
set(bad "")
foreach(f ${files})
  if(FIX)
    execute_process(COMMAND ${CLANG_FORMAT} -i ${f} RESULT_VARIABLE rc)
  else()
    execute_process(COMMAND ${CLANG_FORMAT} --dry-run -Werror ${f}
                    RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  endif()
  if(NOT rc EQUAL 0)
    file(RELATIVE_PATH rel ${SOURCE_DIR} ${f})
    list(APPEND bad ${rel})
  endif()
endforeach()
list(LENGTH files n)
if(bad)
  list(JOIN bad "\n  " listing)
  message(FATAL_ERROR "format: these files differ from .clang-format (`make format` fixes them):\n"
                      "  ${listing}")
endif()
message(STATUS "format: ${n} files follow .clang-format")
