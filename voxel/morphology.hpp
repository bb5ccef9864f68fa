#pragma once
// All pore-space measures of `shearperm morph` in one pass over an image.
#include <array>
#include <cstdint>

#include <nlohmann/json.hpp>

#include "voxel/image.hpp"

namespace shearperm::voxel {

struct PoreMeasures {
  std::int64_t voxels = 0;
  double porosity = 0;
  std::array<double, 3> percolating_porosity{};  // x, y, z
  std::int64_t pore_clusters = 0;
  std::int64_t euler_6 = 0, euler_26 = 0;
  double surface_area = 0;            // [m²], Crofton 13 directions, inside the Crofton region
  double pore_volume = 0;             // [m³], the whole image
  double region_volume = 0;           // [m³], the Crofton region (crofton_surface.hpp)
  double region_pore_volume = 0;      // [m³], the pore inside it
  double surface_density = 0;         // [1/m], surface_area / region_volume
  double surface_to_pore_volume = 0;  // [1/m], surface_area / region_pore_volume; 0 when there is no pore
};

PoreMeasures measure_pore_space(const Image& image);

/// The JSON object `morph` prints (docs/cli.md keys, SI units).
nlohmann::json to_json(const PoreMeasures& m);

}  // namespace shearperm::voxel
