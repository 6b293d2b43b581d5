# The two commands of the README:
#   make demo   set up, build, and run the main job (the paper's cube press)
#   make test   set up, build, and run every test
#   make bench  the benchmark table of docs/performance.md (bench/run_all.sh)
BUILD ?= build
BUILD_TYPE ?= Release
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_ARGS ?=

.PHONY: all deps configure build demo test bench clean python

all: build

deps:
	@scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) $(CMAKE_ARGS) > $(BUILD).configure.log 2>&1 \
	  || { cat $(BUILD).configure.log; exit 1; }
	@sed -n '/-- The following features/,$$p' $(BUILD).configure.log | grep -v '^-- \(Configuring\|Generating\|Build files\)' || true

build: configure
	@cmake --build $(BUILD) -j$(JOBS)

# tofu-run with no argument: the embedded paper cube press, outputs in ./tofu-out/.
# The build's output goes to a log (shown if it fails) to keep the demo short.
demo: configure
	@echo "building into $(BUILD)/ (log: $(BUILD).build.log)"
	@cmake --build $(BUILD) -j$(JOBS) > $(BUILD).build.log 2>&1 || { tail -40 $(BUILD).build.log; exit 1; }
	@$(BUILD)/tools/tofu-run/tofu-run

test: build python
	@cd $(BUILD) && ctest --output-on-failure -j$(JOBS) --timeout 900
	@$(VENV)/bin/python -m pytest -q -p no:cacheprovider tests/python

# The Python package (bindings/python) in the venv $(VENV), with pytest: the
# README's pip command; its CMake build folder build/python/ is kept, so a
# second run only rebuilds what changed.
VENV ?= $(BUILD)/venv
python: deps
	@test -x $(VENV)/bin/python || python3 -m venv $(VENV)
	@$(VENV)/bin/python -m pip install -q --disable-pip-version-check pytest numpy "scikit-build-core>=0.10" "pybind11>=2.12"
	@CMAKE_BUILD_PARALLEL_LEVEL=$(JOBS) $(VENV)/bin/python -m pip install -q --disable-pip-version-check \
	  --no-build-isolation ./bindings/python

bench: build
	@BUILD=$(BUILD) JOBS=$(JOBS) bench/run_all.sh

clean:
	rm -rf $(BUILD) $(BUILD).configure.log $(BUILD).build.log
