MAKEFLAGS += --no-print-directory
# FullAct front door. `make sitl` flies the paper's scenario once per attitude strategy,
# `make test` runs every test (release build with gcc, then an ASan/UBSan build with clang, so both
# compilers build everything), `make bench` the benchmarks, `make format` formats the C++ sources,
# `make docs` regenerates the generated references (docs/parameters.md, docs/scenarios.md's keys),
# `make fuzz` runs every fuzz harness for FUZZ_SECONDS each (make test runs them 30 s each).
# `make firmware` builds the Cortex-M4F image (build/firmware) and runs it under QEMU; `make
# firmware-bench` prints its cost figures (instructions from QEMU -icount, not cycles).
JOBS      ?= 2
BUILD     ?= build/release
ASAN      ?= build/asan
# The sanitizer build optimizes less and keeps only line tables: about a third less compile time,
# and the reports still name file and line. It also compiles as a unity build (CMakeLists.txt, "unity
# builds"), about a third less compile time again.
ASAN_OPT  ?= -O1 -gline-tables-only -DNDEBUG
CMAKE_GEN ?= -G "Unix Makefiles"
# `make test` builds its three trees (release, firmware image, sanitizer) side by side under one job
# server, $(JOBS) jobs in all, so a core one tree leaves idle (its configure step, its last links)
# works on another; then it runs the two ctest suites one after the other. cmake --build joins the
# job server when it is given no -j, which Unix Makefiles can do (not Ninja: other generators build
# the trees one after the other, each with -j$(JOBS)).
BUILD_J   ?= -j$(JOBS)
SHARE_JOBS = $(findstring Unix Makefiles,$(CMAKE_GEN))

.PHONY: all deps configure build test test-release test-asan fuzz bench sitl eval docs format clean \
        firmware firmware-build firmware-bench asan-build test-builds

all: build

deps:
	@bash cmake/deps.sh

$(BUILD)/CMakeCache.txt:
	@cmake -S . -B $(BUILD) $(CMAKE_GEN) -DCMAKE_BUILD_TYPE=Release >/dev/null

configure: deps $(BUILD)/CMakeCache.txt

build: configure
	+@cmake --build $(BUILD) $(BUILD_J)

RELEASE_CTEST = cd $(BUILD) && ctest --output-on-failure -j$(JOBS)
test-release: build firmware-build
	@$(RELEASE_CTEST)

$(ASAN)/CMakeCache.txt:
	@CC=clang CXX=clang++ cmake -S . -B $(ASAN) $(CMAKE_GEN) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$(ASAN_OPT)" -DCMAKE_C_FLAGS_RELWITHDEBINFO="$(ASAN_OPT)" \
	  -DFULLACT_SANITIZE=ON -DFULLACT_BUILD_BENCH=OFF -DCMAKE_UNITY_BUILD=ON >/dev/null

asan-build: deps $(ASAN)/CMakeCache.txt
	+@cmake --build $(ASAN) $(BUILD_J)

ASAN_CTEST = cd $(ASAN) && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --output-on-failure -j$(JOBS) -LE no_sanitize
test-asan: asan-build
	@$(ASAN_CTEST)

test-builds: build firmware-build asan-build

ifneq ($(SHARE_JOBS),)
test: deps
	+@$(MAKE) -j$(JOBS) BUILD_J= test-builds
	@$(RELEASE_CTEST)
	@$(ASAN_CTEST)
else
test: test-release test-asan
endif

# The firmware image (Cortex-M4F, QEMU mps2-an386): its own cross build dir.
FIRMWARE ?= build/firmware
FW_IMAGE  = $(FIRMWARE)/boards/qemu/mps2-an386/fullact_firmware.elf
QEMU_RUN  = qemu-system-arm -M mps2-an386 -nographic -monitor none -serial none -icount shift=0

$(FIRMWARE)/CMakeCache.txt:
	@cmake -S . -B $(FIRMWARE) $(CMAKE_GEN) -DCMAKE_BUILD_TYPE=Release \
	  -DCMAKE_TOOLCHAIN_FILE=$(CURDIR)/cmake/toolchain-arm-none-eabi.cmake >/dev/null

firmware-build: deps $(FIRMWARE)/CMakeCache.txt
	+@cmake --build $(FIRMWARE) $(BUILD_J)

firmware: firmware-build
	@$(QEMU_RUN) -semihosting-config enable=on,target=native,arg=bench -kernel $(FW_IMAGE)

firmware-bench: firmware-build build
	@mkdir -p out/firmware
	@$(BUILD)/boards/sitl/runner/fullact_sitl --quiet --scenario test/firmware/replay_flight.yaml \
	  --out out/firmware/run --record out/firmware/flight.rep >/dev/null
	@python3 boards/qemu/mps2-an386/firmware_bench.py $(FW_IMAGE) \
	  $(FIRMWARE)/boards/qemu/mps2-an386/fullact_firmware.map out/firmware/flight.rep
FUZZ_SECONDS ?= 600
fuzz: asan-build
	@cd $(ASAN) && FULLACT_FUZZ_SECONDS=$(FUZZ_SECONDS) ctest --output-on-failure -j$(JOBS) -L '^fuzz$$' \
	  --timeout $$(( $(FUZZ_SECONDS) + 300 ))

bench: build
	@for b in $(BUILD)/test/bench/bench_*; do [ -x "$$b" ] && "$$b" --benchmark_min_time=0.2 || exit 1; done

sitl: build
	@bash boards/sitl/run_paper_scenario.sh $(BUILD) out/sitl

docs: build
	@$(BUILD)/boards/common/fullact_param_docs docs/parameters.md
	@$(BUILD)/boards/sitl/scenario/fullact_scenario_docs docs/scenarios.md

eval: build
	@$(BUILD)/boards/eval/fullact_eval

format:
	@cmake -DFIX=ON -DSOURCE_DIR=$(CURDIR) -P cmake/check_format.cmake

clean:
	rm -rf build out
