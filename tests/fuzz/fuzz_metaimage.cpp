// libFuzzer: the MetaImage reader. An even first byte fuzzes the header (the rest of the input), read
// beside a valid 4x4x4 data file; an odd one fuzzes the data file (the rest) behind a valid header.
#include "fuzz_input.hpp"
#include "voxel/metaimage_io.hpp"

namespace {
const char kHeader[] =
    "ObjectType = Image\nNDims = 3\nDimSize = 4 4 4\nElementSpacing = 1e-4 1e-4 1e-4\nOffset = 0 0 0\n"
    "ElementType = MET_UCHAR\nElementDataFile = fuzz.raw\n";
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("shearperm-fuzz-mhd-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const bool fuzz_header = data[0] % 2 == 0;
  {
    std::ofstream raw(dir / "fuzz.raw", std::ios::binary);
    if (fuzz_header) raw << std::string(64, '\0');
    else raw.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  {
    std::ofstream header(dir / "fuzz.mhd", std::ios::binary);
    if (fuzz_header) header.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
    else header << kHeader;
  }
  shearperm::fuzz::expect_input_error_or_success([&] { shearperm::voxel::read_metaimage(dir / "fuzz.mhd"); });
  return 0;
}
