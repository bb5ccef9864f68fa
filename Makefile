# The two set-up commands of the README: `make demo` and `make test`.
BUILD ?= build
JOBS  ?= $(shell nproc)
CTEST_ARGS ?=

.PHONY: deps configure build test test-all demo bench clean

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
