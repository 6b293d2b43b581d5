# The two commands of the README:
#   make demo   set up, build, and run the main job (the paper's cube press)
#   make test   set up, build, and run every test
BUILD ?= build
BUILD_TYPE ?= Release
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_ARGS ?=

.PHONY: all deps configure build demo test bench clean

all: build

deps:
	@scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) $(CMAKE_ARGS) > $(BUILD).configure.log 2>&1 \
	  || { cat $(BUILD).configure.log; exit 1; }
	@sed -n '/-- The following features/,$$p' $(BUILD).configure.log | grep -v '^-- \(Configuring\|Generating\|Build files\)' || true

build: configure
	@cmake --build $(BUILD) -j$(JOBS)

demo: build
	@$(BUILD)/examples/paper_cube_press $(BUILD)/cube_press_force.csv

test: build
	@cd $(BUILD) && ctest --output-on-failure -j$(JOBS) --timeout 900

bench: build
	@$(BUILD)/bench/tofu_bench

clean:
	rm -rf $(BUILD) $(BUILD).configure.log
