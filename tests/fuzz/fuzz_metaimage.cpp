// libFuzzer: the MetaImage reader. An even first byte fuzzes the header (the rest of the input), read
// The body, its rejection rule and its oracles: fuzz_targets.hpp (shared with test_fuzz_oracles).
#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  shearperm::fuzz::one_input_metaimage(data, size);
  return 0;
}
