# The two commands of the README:
#   make demo   set up, build, and run the main job (the paper's cube press)
#   make test   set up, build, and run every test
#   make bench  the benchmark table of docs/performance.md (bench/run_all.sh)
BUILD ?= build
BUILD_TYPE ?= Release
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_ARGS ?=

.PHONY: all deps configure build demo test bench clean python tsan asan fuzz fuzz-long fuzz-build

all: build

deps:
	@scripts/install-deps.sh

# The Makefile's builds are test builds: the library's test hooks are on
# (TOFU_TEST_HOOKS; an install or a wheel leaves them out).
configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) -DTOFU_TEST_HOOKS=ON $(CMAKE_ARGS) > $(BUILD).configure.log 2>&1 \
	  || { cat $(BUILD).configure.log; exit 1; }
	@sed -n '/-- The following features/,$$p' $(BUILD).configure.log | grep -v '^-- \(Configuring\|Generating\|Build files\)' || true

build: configure
	@cmake --build $(BUILD) -j$(JOBS)

# tofu-run with no argument: the embedded paper cube press, outputs in ./tofu-out/
# (the summary, force CSV, recording + XDMF, four pictures and the movie press.gif).
# The build's output goes to a log (shown if it fails) to keep the demo short.
demo: configure
	@echo "building into $(BUILD)/ (log: $(BUILD).build.log)"
	@cmake --build $(BUILD) -j$(JOBS) > $(BUILD).build.log 2>&1 || { tail -40 $(BUILD).build.log; exit 1; }
	@$(BUILD)/tools/tofu-run/tofu-run
	@test ! -f tofu-out/press.gif || echo "  movie      tofu-out/press.gif (the press, animated); open tofu-out/recording.h5.xmf in ParaView"

test: build python
	@cd $(BUILD) && ctest --output-on-failure -j$(JOBS) --timeout 900
	@$(VENV)/bin/python -m pytest -q -p no:cacheprovider tests/python

# The Python package (bindings/python) in the venv $(VENV) with every extra
# (libtofu[all]: sweep, dask, io, plot, parquet), pytest, and pybind11-stubgen
# (tests/python/test_stub.py checks the committed stub against it): the README's pip
# command; its CMake build folder build/python/ is kept, so a second run only
# rebuilds what changed.
VENV ?= $(BUILD)/venv
python: deps
	@test -x $(VENV)/bin/python || python3 -m venv $(VENV)
	@$(VENV)/bin/python -m pip install -q --disable-pip-version-check numpy "scikit-build-core>=0.10" "pybind11>=2.12" \
	  meshio vtk pybind11-stubgen
	@CMAKE_BUILD_PARALLEL_LEVEL=$(JOBS) $(VENV)/bin/python -m pip install -q --disable-pip-version-check \
	  --no-build-isolation "./bindings/python[all,test]"

# Sanitizer configurations, each in its own build folder (CI runs tsan):
#   make tsan   the devices, the real-time runner and the tick's worker
#               threads under ThreadSanitizer
#   make asan   the whole C/C++ suite under AddressSanitizer + UBSan (but the
#               outside-consumer build, which has no sanitizer runtime;
#               leaks inside libOSMesa suppressed: tests/lsan.supp)
SANITIZER_ARGS = -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTOFU_TEST_HOOKS=ON -DTOFU_BUILD_BENCH=OFF -DTOFU_BUILD_EXAMPLES=OFF \
  -DTOFU_WITH_SWIG=OFF
tsan: deps
	@cmake -S . -B build-tsan $(SANITIZER_ARGS) -DTOFU_WITH_HDF5=OFF -DTOFU_WITH_OSMESA=OFF \
	  -DCMAKE_C_FLAGS=-fsanitize=thread -DCMAKE_CXX_FLAGS=-fsanitize=thread > build-tsan.configure.log 2>&1 \
	  || { cat build-tsan.configure.log; exit 1; }
	@cmake --build build-tsan -j$(JOBS) > build-tsan.build.log 2>&1 \
	  || { tail -40 build-tsan.build.log; exit 1; }
	@cd build-tsan && TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" \
	  ctest --output-on-failure -R '^(Runner|Device|Safety|Simulated|Determinism\.AnyThread)' --timeout 600
asan: deps
	@cmake -S . -B build-asan $(SANITIZER_ARGS) \
	  -DCMAKE_C_FLAGS="-fsanitize=address,undefined -fno-sanitize-recover=undefined" \
	  -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fno-sanitize-recover=undefined" > build-asan.configure.log 2>&1 \
	  || { cat build-asan.configure.log; exit 1; }
	@cmake --build build-asan -j$(JOBS) > build-asan.build.log 2>&1 || { tail -40 build-asan.build.log; exit 1; }
	@cd build-asan && ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp \
	  ctest --output-on-failure -j$(JOBS) --timeout 900 -E '^install_consumer$$'

# libFuzzer targets (fuzz/, docs/reliability.md), clang with ASan+UBSan on the
# library, the plugins and the targets, in build-fuzz/:
#   make fuzz        each target for FUZZ_RUNS inputs from FUZZ_SEED (a short run of fixed work: .ci/run's)
#   make fuzz-long   each target for FUZZ_TIME seconds, FUZZ_PARALLEL at a time
# Findings: build-fuzz/fuzz/artifacts/<target>/, a table in build-fuzz/fuzz/summary.tsv.
FUZZ_RUNS ?= 2000
FUZZ_SEED ?= 1
FUZZ_TIME ?= 600
FUZZ_PARALLEL ?= 2
FUZZ_ARGS = -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTOFU_BUILD_FUZZ=ON -DTOFU_BUILD_TESTS=OFF \
  -DTOFU_BUILD_BENCH=OFF -DTOFU_BUILD_EXAMPLES=OFF -DTOFU_WITH_SWIG=OFF -DTOFU_WITH_OSMESA=OFF \
  -DTOFU_WARNINGS_AS_ERRORS=OFF
fuzz-build: deps
	@CC=clang CXX=clang++ cmake -S . -B build-fuzz $(FUZZ_ARGS) > build-fuzz.configure.log 2>&1 \
	  || { cat build-fuzz.configure.log; exit 1; }
	@cmake --build build-fuzz -j$(JOBS) > build-fuzz.build.log 2>&1 || { tail -40 build-fuzz.build.log; exit 1; }
fuzz: fuzz-build
	@fuzz/run.sh build-fuzz -runs=$(FUZZ_RUNS) -seed=$(FUZZ_SEED)
fuzz-long: fuzz-build
	@fuzz/run.sh --parallel $(FUZZ_PARALLEL) --keep-going build-fuzz -max_total_time=$(FUZZ_TIME)

bench: build
	@BUILD=$(BUILD) JOBS=$(JOBS) bench/run_all.sh

clean:
	rm -rf $(BUILD) $(BUILD).configure.log $(BUILD).build.log
