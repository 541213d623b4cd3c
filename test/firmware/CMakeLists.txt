# The firmware replay check (docs/performance.md, "Firmware"): fullact_sitl records a flight's
# controller inputs (replay_flight.yaml: saturated allocation, a strategy switch, a rotor failure in
# the plant); the firmware image replays them under qemu-system-arm and the host replays the same
# file through the same library; every rotor command must agree within 1e-5, on every CA_METHOD.
# A host build of the library with fused multiply-add (-mfma -ffp-contract=fast, where the CPU has
# FMA) replays it too, so x86 catches code that contraction breaks (a pseudo-inverse 0 that comes out
# as 3.8e-7 made CA_METHOD 1 differ by 0.98): within 1e-4, since fused rounding itself moves a
# saturated allocation's commands by up to a few 1e-5 (the image is built without contraction,
# cmake/toolchain-arm-none-eabi.cmake). The cross build is its own build
# dir (FULLACT_FIRMWARE_DIR, by default build/firmware as `make firmware` makes it), built once by
# the fixture test FirmwareReplay.BuildImage.
set(FULLACT_FIRMWARE_DIR ${PROJECT_SOURCE_DIR}/build/firmware CACHE PATH
    "Build dir of the firmware image (cross build, cmake/toolchain-arm-none-eabi.cmake)")
set(work ${CMAKE_CURRENT_BINARY_DIR}/replay)
set(record ${work}/flight.rep)
set(check ${CMAKE_CURRENT_SOURCE_DIR}/replay_check.cmake)
set(labels "firmware;no_sanitize")

add_test(NAME FirmwareReplay.Record
  COMMAND ${CMAKE_COMMAND} -E env $<TARGET_FILE:fullact_sitl> --quiet
          --scenario ${CMAKE_CURRENT_SOURCE_DIR}/replay_flight.yaml --out ${work}/run --record ${record})
set_tests_properties(FirmwareReplay.Record PROPERTIES FIXTURES_SETUP replay_record LABELS "${labels}")

find_program(FULLACT_ARM_GXX arm-none-eabi-g++)
find_program(FULLACT_QEMU_ARM qemu-system-arm)
if(FULLACT_ARM_GXX AND FULLACT_QEMU_ARM)
  add_test(NAME FirmwareReplay.BuildImage
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${FULLACT_FIRMWARE_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/build_image.cmake)
  set_tests_properties(FirmwareReplay.BuildImage PROPERTIES FIXTURES_SETUP firmware_image
                       LABELS "${labels}" TIMEOUT 900 RUN_SERIAL TRUE)
  foreach(m 0 1 2)
    add_test(NAME FirmwareReplay.QemuAgreesWithHost.Method${m}
      COMMAND ${CMAKE_COMMAND} -DHOST=$<TARGET_FILE:fullact_replay_host> -DQEMU=${FULLACT_QEMU_ARM}
              -DIMAGE=${FULLACT_FIRMWARE_DIR}/boards/qemu/mps2-an386/fullact_firmware.elf
              -DRECORD=${record} -DMETHOD=${m} -DWORK=${work} -DTOL=1e-5 -P ${check})
    set_tests_properties(FirmwareReplay.QemuAgreesWithHost.Method${m} PROPERTIES
                         FIXTURES_REQUIRED "replay_record;firmware_image" LABELS "${labels}" TIMEOUT 120)
  endforeach()
else()
  message(STATUS "firmware replay check skipped: arm-none-eabi-g++ or qemu-system-arm missing (make deps)")
endif()

# The host replay again over the checked copy of the library (test/CMakeLists.txt), which is built
# with fused multiply-add contraction everywhere when the CPU has FMA.
if(TARGET fullact_checked AND FULLACT_CHECKED_FMA)
  add_executable(fullact_replay_host_fma ${PROJECT_SOURCE_DIR}/boards/replay/Replay.cpp
                 ${PROJECT_SOURCE_DIR}/boards/replay/host_replay.cpp)
  target_include_directories(fullact_replay_host_fma PRIVATE ${PROJECT_SOURCE_DIR}/boards/replay)
  target_link_libraries(fullact_replay_host_fma PRIVATE fullact_checked)
  target_compile_options(fullact_replay_host_fma PRIVATE ${FULLACT_WARNINGS})
  foreach(m 0 1 2)
    add_test(NAME FirmwareReplay.HostFmaAgreesWithHost.Method${m}
      COMMAND ${CMAKE_COMMAND} -DHOST=$<TARGET_FILE:fullact_replay_host>
              -DOTHER=$<TARGET_FILE:fullact_replay_host_fma> -DRECORD=${record} -DMETHOD=${m}
              -DWORK=${work} -DTOL=1e-4 -P ${check})
    set_tests_properties(FirmwareReplay.HostFmaAgreesWithHost.Method${m} PROPERTIES
                         FIXTURES_REQUIRED replay_record LABELS "${labels}" TIMEOUT 120)
  endforeach()
endif()
