// libFuzzer: the DEM state inside `dem` and `shear` checkpoints (World::load), past the header that
// src/shear/checkpoint.cpp checks (magic and fingerprint).
// The body, its rejection rule and its oracles: fuzz_targets.hpp (shared with test_fuzz_oracles).
#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  shearperm::fuzz::one_input_world_state(data, size);
  return 0;
}
