// LBM throughput against the machine's memory bandwidth, one run: a STREAM triad (McCalpin) and
// the D3Q19 update on given images, each with the thread count of OMP_NUM_THREADS.
// Usage: bench_lbm --case=NAME,IMG.mhd[,AXIS] [...] [Google Benchmark flags]
// Roofline: the floor of any scheme is 19 populations read and written once per fluid-node update,
// 19·2·8 = 304 B in double, 152 B in float. The in-place (AA) update moves that on even steps and
// 19 neighbour indices (4 B) more on odd ones: 342 B in double, 190 B in float on average
// (bench/run_lbm_bench.sh prints both fractions).
#include <omp.h>

#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "case_args.hpp"
#include "lbm/fluid_domain.hpp"
#include "lbm/flow_solver.hpp"
#include "lbm/percolation.hpp"
#include "voxel/metaimage_io.hpp"

using namespace shearperm;

namespace {

void stream_triad(benchmark::State& state) {
  const std::size_t n = std::size_t{1} << 24;  // 3 arrays of 128 MiB: far beyond the caches
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  for (auto _ : state) {
    const double s = 3.0;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + s * c[i];
    benchmark::ClobberMemory();
  }
  // STREAM counts 3 x 8 B per element (no write-allocate), as its published figures do
  state.counters["GB_per_s"] = benchmark::Counter(24.0 * static_cast<double>(n) * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["threads"] = omp_get_max_threads();
}

void register_case(const std::string& name, const std::string& path, int axis) {
  const voxel::Image image = voxel::read_metaimage(path);
  const auto pores = lbm::keep_percolating_pores(image.grid.n, image.data, axis, {true, true, true});
  auto domain = std::make_shared<lbm::FluidDomain>(lbm::build_fluid_domain(image.grid.n, pores.solid, {true, true, true}));
  for (const bool single : {false, true})
  benchmark::RegisterBenchmark(("lbm/trt_" + std::string(single ? "float/" : "double/") + name).c_str(), [domain, axis, single](benchmark::State& state) {
    lbm::FlowSettings s;
    s.precision = single ? lbm::Precision::single : lbm::Precision::double_;
    s.axis = axis;
    s.force = {0, 0, 0};
    s.force[axis] = 1e-5;
    s.max_steps = 100;
    s.check_every = 100;
    s.tolerance = 0;  // never converged: exactly max_steps steps
    for (auto _ : state) benchmark::DoNotOptimize(lbm::solve_flow(*domain, s).superficial[axis]);
    const double updates = static_cast<double>(domain->nodes()) * static_cast<double>(s.max_steps);
    state.counters["MFLUPS"] = benchmark::Counter(updates * 1e-6, benchmark::Counter::kIsIterationInvariantRate);
    state.counters["fluid_nodes"] = static_cast<double>(domain->nodes());
    state.counters["threads"] = omp_get_max_threads();
  })->Unit(benchmark::kMillisecond)->UseRealTime();
}

}  // namespace

int main(int argc, char** argv) {
  auto args = shearperm::bench::split_case_args(argc, argv);
  benchmark::RegisterBenchmark("stream_triad", stream_triad)->Unit(benchmark::kMillisecond)->UseRealTime();
  for (const auto& f : args.cases) {
    const std::string axis = f.size() > 2 ? f[2] : "x";
    register_case(f.at(0), f.at(1), axis == "y" ? 1 : axis == "z" ? 2 : 0);
  }
  int n = static_cast<int>(args.rest.size());
  benchmark::Initialize(&n, args.rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
