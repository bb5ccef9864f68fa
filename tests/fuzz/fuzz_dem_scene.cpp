// libFuzzer: the `shearperm dem` scene reader (TOML); packing files it names are refused as input.
#include "dem/scene.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = shearperm::fuzz::write_input("scene.toml", data, size);
  const shearperm::dem::PackingReader no_files = [](const std::filesystem::path& p) -> std::vector<std::array<double, 4>> {
    throw shearperm::InputError(p.string(), 0, "no packing files while fuzzing", "");
  };
  shearperm::fuzz::expect_input_error_or_success([&] { shearperm::dem::load_scene(path, {}, no_files); });
  return 0;
}
