// libFuzzer: the `shearperm dem` scene reader (TOML); packing files it names are refused as input.
// The body, its rejection rule and its oracles: fuzz_targets.hpp (shared with test_fuzz_oracles).
#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  shearperm::fuzz::one_input_dem_scene(data, size);
  return 0;
}
