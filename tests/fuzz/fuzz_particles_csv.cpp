// libFuzzer: the particle CSV reader (voxelize, surface-reference, sample-packing output).
#include "fuzz_input.hpp"
#include "voxel/particles_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = shearperm::fuzz::write_input("particles.csv", data, size);
  shearperm::fuzz::expect_input_error_or_success([&] { shearperm::voxel::read_particles_csv(path); });
  return 0;
}
