#pragma once
// The grains between the phases: a World's grains as a particle file (sparse.csv, packing.csv:
// 17 digits, read back bit for bit), and the compacted grains as the shear builds them.
#include <utility>

#include "dem/shear_scene.hpp"
#include "voxel/particles_io.hpp"

namespace shearperm::shear {

/// The World's grains in their original order, its box periodic in x, y and z.
voxel::Packing packing_of(const dem::World& w);

/// The compacted grains from packing.csv (fresh runs too, so that a resumed run starts from the
/// very same numbers). Throws InputError for a file without its '# box:' line.
std::pair<dem::Particles, PeriodicBox> read_compacted(const std::filesystem::path& path, const dem::ShearScene& sc);

}  // namespace shearperm::shear
