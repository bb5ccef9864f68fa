#pragma once
// Particle CSV files (docs/formats.md): one header row with at least x,y,z,r; optional
// id,vx,vy,vz,wx,wy,wz,rot_x,rot_y,rot_z,fixed; leading '#' lines carry metadata as "# key: value"
// (box: x0,y0,z0,x1,y1,z1; periodic: e.g. xz; strain: 0.02).
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "voxel/geometry.hpp"

namespace shearperm::voxel {

struct Packing {
  std::vector<Sphere> spheres;
  std::optional<Box> box;                    // "# box:" metadata, the DEM cell
  std::array<bool, 3> periodic{false, false, false};  // "# periodic:" metadata
  std::optional<double> strain;              // "# strain:" metadata
};

/// Reads a particle CSV. Throws InputError naming the file and line for: an unreadable file, no
/// header, a missing x/y/z/r column, a duplicated column, a row with the wrong number of fields, a
/// field that is not a finite number (NaN, inf, text), r <= 0, bad metadata.
Packing read_particles_csv(const std::filesystem::path& path);

/// Writes x,y,z,r (and the metadata) atomically.
void write_particles_csv(const std::filesystem::path& path, const Packing& packing);

/// Parses "x", "xz", "x,z", "none" into per-axis flags; throws InputError for other letters.
std::array<bool, 3> parse_periodic_axes(const std::string& text, const std::string& where);

}  // namespace shearperm::voxel
