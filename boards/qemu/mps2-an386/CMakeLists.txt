# board: qemu/mps2-an386 -- the FullAct firmware image for QEMU's Cortex-M4F machine (the paper's
# autopilot is a Cortex-M4F): startup code, a linker script without a heap, a semihosting console,
# the airframe's parameters compiled in as a table generated from its .params file.
set(FULLACT_FIRMWARE_AIRFRAME ${PROJECT_SOURCE_DIR}/boards/airframes/paper_hexa.params
    CACHE FILEPATH "Airframe .params file compiled into the firmware image")
set(gen ${CMAKE_CURRENT_BINARY_DIR}/airframe_params.cpp)
add_custom_command(OUTPUT ${gen}
  COMMAND ${CMAKE_COMMAND} -DPARAMS=${FULLACT_FIRMWARE_AIRFRAME}
          -DOUT=${gen}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/gen_param_table.cmake
  DEPENDS ${FULLACT_FIRMWARE_AIRFRAME} ${CMAKE_CURRENT_SOURCE_DIR}/gen_param_table.cmake
  COMMENT "Airframe parameter table from ${FULLACT_FIRMWARE_AIRFRAME}")

set(ld ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld)
add_executable(fullact_firmware main.cpp board.cpp startup.cpp ${gen})
set_target_properties(fullact_firmware PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${ld})
target_include_directories(fullact_firmware PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fullact_firmware PRIVATE fullact::fullact fullact_replay)
target_compile_options(fullact_firmware PRIVATE ${FULLACT_WARNINGS})
# Newlib's C library for memcpy, strcmp and the float maths; no syscalls library, no heap: the
# linker script defines no heap and nothing provides _sbrk, so any malloc use fails the link.
target_link_options(fullact_firmware PRIVATE -T${ld} -nostartfiles --specs=nano.specs
                    -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/fullact_firmware.map -Wl,--print-memory-usage)
# The proof, after every link: no heap symbol made it into the image.
add_custom_command(TARGET fullact_firmware POST_BUILD
  COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DELF=$<TARGET_FILE:fullact_firmware>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_heap.cmake)
