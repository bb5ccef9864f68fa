// libFuzzer: the LBM checkpoint reader (`perm --checkpoint F --resume`).
#include "fuzz_input.hpp"
#include "lbm/checkpoint.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = shearperm::fuzz::write_input("perm.ck", data, size);
  shearperm::fuzz::expect_input_error_or_success([&] { shearperm::lbm::read_checkpoint(path); });
  return 0;
}
