// libFuzzer: the DEM state inside `dem` and `shear` checkpoints (World::load), past the header that
// src/shear/checkpoint.cpp checks (magic and fingerprint). The app reports its std::runtime_error as bad
// input; the fuzzer looks for crashes, sanitizer reports, hangs and huge allocations.
#include <sstream>

#include "dem/world.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace shearperm::dem;
  Particles p;
  p.add(Vec3(0, 0, 0), 1e-3, 0, 2650);
  p.add(Vec3(1.9e-3, 0, 0), 1e-3, 0, 2650);
  Settings s;
  s.dt = 1e-8;
  World w(p, {{"quartz", 29e9, 0.15, 2650, 0.5, 0.12}}, {}, PeriodicBox{}, s);
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    w.load(in);
  } catch (const std::runtime_error&) {  // the app turns these into one line, exit 2
  }
  return 0;
}
