#include "voxel/morphology.hpp"

#include "voxel/crofton_surface.hpp"
#include "voxel/euler_number.hpp"
#include "voxel/pore_clusters.hpp"

namespace shearperm::voxel {

PoreMeasures measure_pore_space(const Image& image) {
  PoreMeasures m;
  m.voxels = static_cast<std::int64_t>(image.data.size());
  m.porosity = porosity(image);
  const PoreClusters clusters = label_pore_clusters(image);
  m.pore_clusters = static_cast<std::int64_t>(clusters.count());
  for (int a = 0; a < 3; ++a) m.percolating_porosity[a] = percolating_porosity(image, clusters, a);
  const auto histogram = pore_configuration_histogram(image);
  m.euler_6 = euler_number(histogram, 6);
  m.euler_26 = euler_number(histogram, 26);
  m.surface_area = crofton_surface_area(image);
  m.pore_volume = m.porosity * static_cast<double>(m.voxels) * image.grid.voxel_volume();
  const CroftonRegion region = crofton_region(image);  // the area's own region: S/V without the border bias
  m.region_volume = region.volume;
  m.region_pore_volume = region.pore_volume;
  m.surface_density = region.volume > 0 ? m.surface_area / region.volume : 0.0;
  m.surface_to_pore_volume = region.pore_volume > 0 ? m.surface_area / region.pore_volume : 0.0;
  return m;
}

nlohmann::json to_json(const PoreMeasures& m) {
  return nlohmann::json{
      {"voxels", m.voxels},
      {"porosity", m.porosity},
      {"percolating_porosity_x", m.percolating_porosity[0]},
      {"percolating_porosity_y", m.percolating_porosity[1]},
      {"percolating_porosity_z", m.percolating_porosity[2]},
      {"pore_clusters", m.pore_clusters},
      {"euler_6", m.euler_6},
      {"euler_26", m.euler_26},
      {"surface_area", m.surface_area},
      {"pore_volume", m.pore_volume},
      {"region_volume", m.region_volume},
      {"region_pore_volume", m.region_pore_volume},
      {"surface_density", m.surface_density},
      {"surface_to_pore_volume", m.surface_to_pore_volume},
  };
}

}  // namespace shearperm::voxel
