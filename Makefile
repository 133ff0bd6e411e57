# Two commands on a fresh Debian 12 machine: `make demo` and `make test`.
# Each installs the missing Debian packages, configures and builds into $(BUILD), then runs.

BUILD       ?= build
BUILD_TYPE  ?= Release
CMAKE_FLAGS ?=
GENERATOR   := $(if $(shell command -v ninja 2>/dev/null),-G Ninja,)
ANFIS       := $(BUILD)/cli/anfis
JOBS        ?= $(shell nproc 2>/dev/null || echo 2)

.PHONY: all deps configure build test demo data models bench firmware format clean

all: build

deps:
	@scripts/install-deps.sh

configure: deps
	@if [ -f $(BUILD)/CMakeCache.txt ]; then \
	  cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) $(CMAKE_FLAGS) > /dev/null; \
	else \
	  cmake -S . -B $(BUILD) $(GENERATOR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) $(CMAKE_FLAGS); \
	fi

build: configure
	cmake --build $(BUILD) --parallel $(JOBS)

test: build
	ctest --test-dir $(BUILD) --output-on-failure --parallel $(JOBS)

demo: build
	@scripts/demo.sh $(ANFIS)

# Regenerates the committed default data set in data/ byte-identically.
data: build
	@scripts/make-data.sh $(ANFIS)

# Retrains the committed default observers in models/observers/ from data/ (structure search,
# training, held-out validation); the models are byte-identical on every run.
models: build
	@scripts/make-models.sh $(ANFIS)

bench: build
	$(BUILD)/bench/anfis_bench_plant
	$(BUILD)/bench/anfis_bench_interop --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

# Cross-builds the generated FDI for a Cortex-M4F in float and double (firmware/, BENCHMARKS.md):
# the images and their link-time checks (no heap, no exceptions, stack, flash and RAM bounds).
firmware: configure
	cmake --build $(BUILD) --target anfis_firmware

format:
	find core runtime plant trainer codegen report validation cli tests bench firmware -name '*.h' -o -name '*.cc' | xargs clang-format -i

clean:
	rm -rf $(BUILD)
