# rths — top-level commands. Each first runs scripts/install-deps (idempotent, Debian packages).
#   make demo   install what is missing, build, run the seed-002 benchmark table
#   make test   install, build, run every test (ctest: C++ and Python)
#   make bench  install, build, run the benchmarks
#   make fuzz   install, build the libFuzzer targets with clang in $(FUZZ_BUILD), run each for
#               FUZZ_SECONDS (default 180)

BUILD ?= build
JOBS  ?= $(shell nproc)
# The El Centro record the demo and the tests use is committed (data/ground_motions/); other
# records are found through RTHS_DATA_PATH, which the Makefile leaves as it finds it.

FUZZ_BUILD   ?= build-fuzz
FUZZ_SECONDS ?= 180

.PHONY: all deps configure build demo test bench fuzz clean

all: build

deps:
	@scripts/install-deps

# Ninja when it is installed: it starts compiling a library before the libraries it links are
# built, so both cores stay busy; a build tree already configured keeps its generator.
GENERATOR ?= $(if $(wildcard $(BUILD)/CMakeCache.txt),,$(if $(shell which ninja 2>/dev/null),-G Ninja))

configure: deps
	@cmake -S . -B $(BUILD) $(GENERATOR) -DCMAKE_BUILD_TYPE=Release > $(BUILD).configure.log 2>&1 || (cat $(BUILD).configure.log; exit 1)

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# The demo needs the CLI alone: its libraries, not the tests, benchmarks or Python module.
demo: configure
	@cmake --build $(BUILD) -j $(JOBS) --target rths
	@scripts/demo $(BUILD)

# The tests' scratch files go under the build tree (TMPDIR), so two checkouts tested at once on one
# machine do not share /tmp paths.
test: build
	@mkdir -p $(BUILD)/tmp
	@cd $(BUILD) && TMPDIR=$(abspath $(BUILD))/tmp ctest --output-on-failure -j $(JOBS) --timeout 900

bench: build
	@scripts/bench $(BUILD)

fuzz: deps
	@scripts/install-deps --fuzz
	@cmake -S . -B $(FUZZ_BUILD) -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
	  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRTHS_FUZZ=ON -DRTHS_BUILD_BENCH=OFF \
	  > $(FUZZ_BUILD).configure.log 2>&1 || (cat $(FUZZ_BUILD).configure.log; exit 1)
	@cmake --build $(FUZZ_BUILD) -j $(JOBS) --target wire_decode_fuzz scenario_fuzz
	@scripts/fuzz $(FUZZ_BUILD) $(FUZZ_SECONDS)

clean:
	rm -rf $(BUILD) $(BUILD).configure.log $(FUZZ_BUILD) $(FUZZ_BUILD).configure.log
