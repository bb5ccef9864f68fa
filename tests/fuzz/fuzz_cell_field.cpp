// libFuzzer: FIELD.json, the input of `shearperm upscale`.
#include "fuzz_input.hpp"
#include "upscale/cell_field_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = shearperm::fuzz::write_input("field.json", data, size);
  shearperm::fuzz::expect_input_error_or_success([&] { shearperm::upscale::read_cell_field_json(path.string()); });
  return 0;
}
