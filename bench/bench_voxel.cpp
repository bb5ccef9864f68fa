// Voxel-stage kernels on the same inputs, one run: the three voxelizers and the morphology.
// Usage: bench_voxel --case=NAME,PACKING.csv,DX [--case=…] [Google Benchmark flags]
// Threads: OMP_NUM_THREADS for OpenMP; TBB (used by OpenVDB) is capped to the same number.
#include <cstdlib>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <omp.h>
#include <tbb/global_control.h>

#include "case_args.hpp"
#include "voxel/euler_number.hpp"
#include "voxel/morphology.hpp"
#include "voxel/particles_io.hpp"
#include "voxel/pore_clusters.hpp"
#include "voxel/voxelize.hpp"

using namespace shearperm::voxel;

namespace {

struct Case {
  std::string name;
  Packing packing;
  VoxelizeSpec spec;
};

void set_counters(benchmark::State& state, std::size_t voxels) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * voxels));
  state.counters["Mvoxel_per_s"] = benchmark::Counter(static_cast<double>(voxels) * 1e-6, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["threads"] = omp_get_max_threads();
}

void register_case(const Case& c) {
  for (VoxelMethod m : {VoxelMethod::seedfill, VoxelMethod::raster, VoxelMethod::openvdb}) {
    if (m == VoxelMethod::openvdb && !openvdb_available()) continue;
    benchmark::RegisterBenchmark(("voxelize/" + to_string(m) + "/" + c.name).c_str(), [c, m](benchmark::State& state) {
      VoxelizeSpec spec = c.spec;
      spec.method = m;
      std::size_t voxels = 0;
      for (auto _ : state) {
        const Image img = voxelize(c.packing.spheres, spec);
        voxels = img.data.size();
        benchmark::DoNotOptimize(img.data.data());
      }
      set_counters(state, voxels);
    })->Unit(benchmark::kMillisecond)->UseRealTime();
  }
  auto image = std::make_shared<Image>(voxelize(c.packing.spheres, c.spec));
  benchmark::RegisterBenchmark(("morph/all/" + c.name).c_str(), [image](benchmark::State& state) {
    for (auto _ : state) benchmark::DoNotOptimize(measure_pore_space(*image));
    set_counters(state, image->data.size());
  })->Unit(benchmark::kMillisecond)->UseRealTime();
  // the part scikit-image does too: Euler numbers (6 and 26) and the 6-connected labels
  benchmark::RegisterBenchmark(("morph/euler_label/" + c.name).c_str(), [image](benchmark::State& state) {
    for (auto _ : state) {
      const auto h = pore_configuration_histogram(*image);
      benchmark::DoNotOptimize(euler_number(h, 6) + euler_number(h, 26));
      benchmark::DoNotOptimize(label_pore_clusters(*image).count());
    }
    set_counters(state, image->data.size());
  })->Unit(benchmark::kMillisecond)->UseRealTime();
}

}  // namespace

int main(int argc, char** argv) {
  auto args = shearperm::bench::split_case_args(argc, argv);
  std::vector<Case> cases;
  for (const auto& f : args.cases) {
    Case c;
    c.name = f.at(0);
    c.packing = read_particles_csv(f.at(1));
    c.spec.dx = std::stod(f.at(2));
    c.spec.box = *c.packing.box;
    c.spec.cell = c.packing.box;
    c.spec.periodic = c.packing.periodic;
    c.spec.method = VoxelMethod::raster;
    cases.push_back(std::move(c));
  }
  tbb::global_control tbb_threads(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(omp_get_max_threads()));
  for (const Case& c : cases) register_case(c);
  int n = static_cast<int>(args.rest.size());
  benchmark::Initialize(&n, args.rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
