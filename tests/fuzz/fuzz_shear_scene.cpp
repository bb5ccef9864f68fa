// libFuzzer: the `shearperm shear` / `reproduce` scene reader (TOML).
#include "dem/shear_scene.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = shearperm::fuzz::write_input("shear.toml", data, size);
  shearperm::fuzz::expect_input_error_or_success([&] { shearperm::dem::load_shear_scene(path, {}); });
  return 0;
}
