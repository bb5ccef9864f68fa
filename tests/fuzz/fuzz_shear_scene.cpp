// libFuzzer: the `shearperm shear` / `reproduce` scene reader (TOML). An accepted scene must be
// The body, its rejection rule and its oracles: fuzz_targets.hpp (shared with test_fuzz_oracles).
#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  shearperm::fuzz::one_input_shear_scene(data, size);
  return 0;
}
