// libFuzzer: FIELD.json, the input of `shearperm upscale`. An accepted field must be valid (finite,
// The body, its rejection rule and its oracles: fuzz_targets.hpp (shared with test_fuzz_oracles).
#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  shearperm::fuzz::one_input_cell_field(data, size);
  return 0;
}
