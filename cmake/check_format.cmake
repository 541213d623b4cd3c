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
# One clang-format process for all files: started once per file the check took about 30 s of CPU
# (mostly process start-up), in one process under 2 s. --dry-run -Werror goes on past the first file
# that differs and names each one in its diagnostics.
set(bad "")
if(FIX)
  execute_process(COMMAND ${CLANG_FORMAT} -i ${files} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "format: clang-format -i failed")
  endif()
else()
  execute_process(COMMAND ${CLANG_FORMAT} --dry-run -Werror ${files}
                  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(REGEX MATCHALL "[^\n]+:[0-9]+:[0-9]+: error: code should be clang-formatted" hits "${err}")
    foreach(hit ${hits})
      string(REGEX REPLACE ":[0-9]+:[0-9]+: error: .*" "" f "${hit}")
      file(RELATIVE_PATH rel ${SOURCE_DIR} ${f})
      list(APPEND bad ${rel})
    endforeach()
    list(REMOVE_DUPLICATES bad)
    if(NOT bad)
      message(FATAL_ERROR "format: clang-format failed:\n${err}")
    endif()
  endif()
endif()
list(LENGTH files n)
if(bad)
  list(JOIN bad "\n  " listing)
  message(FATAL_ERROR "format: these files differ from .clang-format (`make format` fixes them):\n"
                      "  ${listing}")
endif()
message(STATUS "format: ${n} files follow .clang-format")
