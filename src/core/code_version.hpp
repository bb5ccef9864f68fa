#pragma once
// The code this binary was built from, as hashes of its sources made at build time
// (src/core/code_hashes.cmake): one per code unit, a module ("core", "voxel", "lbm", "dem",
// "micro", "shear", "upscale", "foam", "report") or one file stem of src/pipeline ("pipeline/rev",
// "stages/perm"). A cached result computed by other code is known by them: the campaign's stage
// fingerprints hold the hashes of the units each stage calls, so that an upgraded binary reruns
// what its changes touch and nothing else.
#include <map>
#include <string>
#include <vector>

namespace shearperm {

/// Unit name -> 16 hex digits of the SHA-256 of its files (their paths and contents).
const std::map<std::string, std::string>& source_hashes();

/// The hash of `unit` in `hashes` ("absent" for a unit that has no sources, so that adding its
/// first file counts as a change).
inline std::string unit_hash(const std::map<std::string, std::string>& hashes, const std::string& unit) {
  const auto it = hashes.find(unit);
  return it == hashes.end() ? std::string("absent") : it->second;
}

}  // namespace shearperm
