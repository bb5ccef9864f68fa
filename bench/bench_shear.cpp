// Per-step cost of the shear phase on a dense assembly of any size: a compacted periodic packing
// (RUN/packing.csv of `shearperm shear`) tiled NX x NY x NZ times (a periodic cell tiles into a
// valid dense packing), given platens and sheared for STEPS steps after a warm-up; prints one JSON
// line (grains, dt, seconds per step, particle-steps per second, threads, contact kernel). KERNEL:
// scalar, vector (the best level this CPU runs), vector-sse2, vector-avx2 or vector-avx512; by
// default the World's default. With the default scene's
// packing tiled 2 x 2 x 2 (~115,000 grains, 40 x 120 x 16 mm) it measures a paper-sized step.
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "core/csv_table.hpp"
#include "core/parse.hpp"
#include "dem/contact_lanes.hpp"
#include "dem/simple_shear.hpp"

using namespace shearperm;

int main(int argc, char** argv) {
  if (argc != 6 && argc != 7) {
    std::fprintf(stderr, "usage: bench_shear PACKING.csv NX NY NZ STEPS [scalar|vector|vector-sse2|vector-avx2|vector-avx512]\n");
    return 2;
  }
  dem::Settings s;
  if (argc == 7) {
    const std::string kernel = argv[6];
    const auto levels = {std::pair{"vector", dem::LaneIsa::automatic}, {"vector-sse2", dem::LaneIsa::sse2},
                         {"vector-avx2", dem::LaneIsa::avx2}, {"vector-avx512", dem::LaneIsa::avx512}};
    bool known = kernel == "scalar";
    if (known) s.contact_kernel = dem::ContactKernel::scalar;
    for (const auto& [name, isa] : levels)
      if (kernel == name) s.contact_kernel = dem::ContactKernel::vector, s.lane_isa = isa, known = true;
    if (!known) {
      std::fprintf(stderr, "bench_shear: unknown kernel '%s' (scalar, vector, vector-sse2, vector-avx2, vector-avx512)\n", kernel.c_str());
      return 2;
    }
  }
  const CsvTable t = read_csv_table(argv[1]);
  const auto b = parse_double_list<6>(t.metadata.at("box"), ',', SourcePos{argv[1], 0}, "box");
  const int tiles[3] = {std::stoi(argv[2]), std::stoi(argv[3]), std::stoi(argv[4])};
  const long steps = std::stol(argv[5]);
  const dem::Vec3 lo(b[0], b[1], b[2]), size(b[3] - b[0], b[4] - b[1], b[5] - b[2]);
  dem::Particles p;
  for (int k = 0; k < tiles[2]; ++k)
    for (int j = 0; j < tiles[1]; ++j)
      for (int i = 0; i < tiles[0]; ++i)
        for (std::size_t g = 0; g < t.rows(); ++g)
          p.add(dem::Vec3(t.column("x")[g] + i * size[0], t.column("y")[g] + j * size[1], t.column("z")[g] + k * size[2]), t.column("r")[g], 0, 2650);
  PeriodicBox cell;
  cell.lo = lo;
  cell.hi = lo + dem::Vec3(tiles[0] * size[0], tiles[1] * size[1], tiles[2] * size[2]);
  cell.periodic = {true, true, true};
  s.safety = 0.3;  // as the shear scenes
  s.record_contacts = false;
  dem::ShearSettings sh;
  sh.platen_thickness = 2e-3;
  sh.shear_rate = 1e-3 / (1e-3 * std::sqrt(2650 / 416e3));  // I = 1e-3
  dem::SimpleShear shear(p, {{"quartz", 29e9, 0.15, 2650, 0.5, 0.12}}, cell, s, sh);
  for (int w = 0; w < 100; ++w) shear.step();
  const auto start = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) shear.step();
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string kernel = s.contact_kernel == dem::ContactKernel::scalar ? "scalar" : "vector-" + dem::lane_isa_name(dem::runnable_lane_isa(s.lane_isa));
  std::printf("{\"grains\": %zu, \"dt\": %.6e, \"shear_rate\": %.6e, \"steps\": %ld, \"seconds_per_step\": %.6e, \"particle_steps_per_s\": %.6e, \"threads\": %d, \"kernel\": \"%s\"}\n",
              p.size(), shear.world().dt(), sh.shear_rate, steps, secs / static_cast<double>(steps),
              static_cast<double>(p.size()) * static_cast<double>(steps) / secs, omp_get_max_threads(), kernel.c_str());
  return 0;
}
