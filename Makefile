# The two set-up commands of the README: `make demo` and `make test`.
BUILD ?= build
JOBS  ?= $(shell nproc)
CTEST_ARGS ?=

.PHONY: deps configure build test test-all test-sanitize fuzz demo bench clean

deps:
	bash scripts/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: configure
	cmake --build $(BUILD) -j $(JOBS)

# default suite: everything but the `slow` label (unit and crosscheck tests)
test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -LE slow $(CTEST_ARGS)

test-all: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) $(CTEST_ARGS)

# AddressSanitizer + UndefinedBehaviorSanitizer build (its own folder) running the unit tests; the
# three command-line scripts that compact and shear whole DEM scenes (the code paths of the
# Compaction and SimpleShear GoogleTest cases) run 3-5x over their time limits there and are left out
SANITIZE_BUILD ?= build-sanitize
SANITIZE_SKIP ?= ^cli[.](shear|shear_resume|reproduce)$$
test-sanitize: deps
	cmake -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSHEARPERM_SANITIZE=ON -DSHEARPERM_BUILD_BENCH=OFF
	cmake --build $(SANITIZE_BUILD) -j $(JOBS)
	cd $(SANITIZE_BUILD) && ctest --output-on-failure -j $(JOBS) -L unit -E '$(SANITIZE_SKIP)' $(CTEST_ARGS)

# libFuzzer targets of the input readers (clang, its own folder), each run for 60 s: ctest -L fuzz
FUZZ_BUILD ?= build-fuzz
fuzz: deps
	cmake -S . -B $(FUZZ_BUILD) -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSHEARPERM_FUZZ=ON \
	  -DSHEARPERM_BUILD_TESTS=OFF -DSHEARPERM_BUILD_BENCH=OFF -DSHEARPERM_WITH_OPENVDB=OFF -DSHEARPERM_WITH_CGAL=OFF
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target fuzzers
	cd $(FUZZ_BUILD) && ctest --output-on-failure -L fuzz $(CTEST_ARGS)

demo: build
	bash scripts/demo.sh $(BUILD)

# benchmarks with their peers (scikit-image, OpenVDB, Palabos, OpenFOAM, LIGGGHTS, YADE); tables on stdout, data in bench-out/
bench: build
	bash bench/run_voxel_bench.sh $(BUILD)
	bash bench/run_lbm_bench.sh $(BUILD)
	bash bench/run_palabos_bench.sh $(BUILD)
	bash bench/run_foam_bench.sh $(BUILD)
	bash bench/run_dem_bench.sh $(BUILD)
	bash bench/run_shear_bench.sh $(BUILD)

clean:
	rm -rf $(BUILD)
