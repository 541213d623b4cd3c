# Cross-compiling FullAct for a Cortex-M4F autopilot (the paper's Pixracer is an STM32F427), hard
# float, bare metal: `cmake -S . -B build/firmware -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-arm-none-eabi.cmake`
# (what `make firmware` does). Debian's gcc-arm-none-eabi with newlib (make deps).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
# No host program can run: try_compile builds a static library instead of linking an executable.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
set(FULLACT_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
set(CMAKE_C_FLAGS_INIT "${FULLACT_CPU_FLAGS} -ffunction-sections -fdata-sections")
# -ffp-contract=off: no multiply-add fused across a C++ expression, so the image rounds as the x86
# host does (which has no FMA without -mfma) and a recorded flight replays within 1e-5 of the host
# (test/firmware). With contraction the two differ by rounding, which the allocation LP's
# tolerances and the attitude loop can turn into 1e-5 .. 4e-5 in a rotor command; the host build
# with -mfma -ffp-contract=fast checks that nothing turns it into more (docs/performance.md).
set(CMAKE_CXX_FLAGS_INIT
    "${FULLACT_CPU_FLAGS} -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti -fno-threadsafe-statics -ffp-contract=off")
set(CMAKE_ASM_FLAGS_INIT "${FULLACT_CPU_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${FULLACT_CPU_FLAGS} -Wl,--gc-sections")
# Headers-only host packages (Eigen) are found where the host has them; libraries and programs are
# the cross toolchain's.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_CXX_FLAGS_RELEASE_INIT "-O2 -DNDEBUG")
set(CMAKE_C_FLAGS_RELEASE_INIT "-O2 -DNDEBUG")
