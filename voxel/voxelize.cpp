#include "voxel/voxelize.hpp"

#include "core/error.hpp"
#include "voxel/periodic_images.hpp"
#include "voxel/voxelize_raster.hpp"
#include "voxel/voxelize_seedfill.hpp"
#ifdef SHEARPERM_HAVE_OPENVDB
#include "voxel/voxelize_openvdb.hpp"
#endif

namespace shearperm::voxel {

bool openvdb_available() {
#ifdef SHEARPERM_HAVE_OPENVDB
  return true;
#else
  return false;
#endif
}

VoxelMethod parse_voxel_method(const std::string& name) {
  if (name == "seedfill") return VoxelMethod::seedfill;
  if (name == "raster") return VoxelMethod::raster;
  if (name == "openvdb") {
    if (!openvdb_available()) throw InputError("--method openvdb: this build has no OpenVDB", "reconfigure with -DSHEARPERM_WITH_OPENVDB=ON");
    return VoxelMethod::openvdb;
  }
  throw InputError("--method '" + name + "' is unknown", "use seedfill, raster or openvdb");
}

std::string to_string(VoxelMethod m) {
  switch (m) {
    case VoxelMethod::seedfill: return "seedfill";
    case VoxelMethod::raster: return "raster";
    case VoxelMethod::openvdb: return "openvdb";
  }
  return "?";
}

std::uint64_t voxelize_memory_bytes(const VoxelizeSpec& spec) {
  const auto voxels = static_cast<std::uint64_t>(grid_for_box(spec.box, spec.dx).size());
  return spec.method == VoxelMethod::openvdb ? 2 * voxels : voxels;
}

Image voxelize(const std::vector<Sphere>& spheres, const VoxelizeSpec& spec) {
  Image image(grid_for_box(spec.box, spec.dx));
  const bool any_periodic = spec.periodic[0] || spec.periodic[1] || spec.periodic[2];
  if (any_periodic && !spec.cell)
    throw InputError("periodic axes given but no periodic cell", "pass --cell x0,y0,z0,x1,y1,z1 or put a '# box:' line in the particle file");
  const std::vector<Sphere> visible = spheres_meeting_box(spheres, spec.box, spec.periodic, spec.cell.value_or(spec.box));
  switch (spec.method) {
    case VoxelMethod::seedfill: voxelize_seedfill(visible, image); break;
    case VoxelMethod::raster: voxelize_raster(visible, image); break;
    case VoxelMethod::openvdb:
#ifdef SHEARPERM_HAVE_OPENVDB
      voxelize_openvdb(visible, image);
#endif
      break;
  }
  return image;
}

}  // namespace shearperm::voxel
