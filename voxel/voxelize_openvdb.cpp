#include "voxel/voxelize_openvdb.hpp"

#include <omp.h>
#include <openvdb/openvdb.h>
#include <tbb/global_control.h>
#include <openvdb/tools/LevelSetUtil.h>
#include <openvdb/tools/ParticlesToLevelSet.h>
#include <openvdb/tools/SignedFloodFill.h>

#include "core/error.hpp"

namespace shearperm::voxel {
namespace {

/// The particle-list interface ParticlesToLevelSet expects (positions and radii in world units).
class SphereList {
public:
  using PosType = openvdb::Vec3R;
  explicit SphereList(const std::vector<Sphere>& spheres) : spheres_(spheres) {}
  std::size_t size() const { return spheres_.size(); }
  void getPos(std::size_t n, openvdb::Vec3R& xyz) const { xyz = openvdb::Vec3R(spheres_[n].x, spheres_[n].y, spheres_[n].z); }
  void getPosRad(std::size_t n, openvdb::Vec3R& xyz, openvdb::Real& radius) const {
    getPos(n, xyz);
    radius = spheres_[n].r;
  }

private:
  const std::vector<Sphere>& spheres_;
};

}  // namespace

void voxelize_openvdb(const std::vector<Sphere>& spheres, Image& image) {
  openvdb::initialize();
  // OpenVDB threads with TBB: hold it to the OpenMP thread count (--threads) like the other voxelizers
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(omp_get_max_threads()));
  const VoxelGrid& g = image.grid;
  const float half_width = 3.0f;  // narrow band, in voxels
  auto grid = openvdb::FloatGrid::create(half_width * static_cast<float>(g.dx));
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  auto transform = openvdb::math::Transform::createLinearTransform(g.dx);
  transform->postTranslate(openvdb::Vec3d(g.origin[0] + 0.5 * g.dx, g.origin[1] + 0.5 * g.dx, g.origin[2] + 0.5 * g.dx));
  grid->setTransform(transform);

  openvdb::tools::ParticlesToLevelSet<openvdb::FloatGrid> raster(*grid);
  raster.setRmin(0.0);  // default 1.5 voxels would drop small spheres
  raster.setRmax(1e30);
  raster.rasterizeSpheres(SphereList(spheres));
  raster.finalize(/*prune=*/true);
  if (raster.getMinCount() > 0 || raster.getMaxCount() > 0)
    throw RuntimeError("OpenVDB ignored " + std::to_string(raster.getMinCount() + raster.getMaxCount()) + " spheres");
  openvdb::tools::signedFloodFill(grid->tree());  // interior far from the surface becomes negative

  const auto accessor = grid->getConstAccessor();
  for (std::int64_t k = 0; k < g.n[2]; ++k)
    for (std::int64_t j = 0; j < g.n[1]; ++j)
      for (std::int64_t i = 0; i < g.n[0]; ++i)
        if (accessor.getValue(openvdb::Coord(static_cast<int>(i), static_cast<int>(j), static_cast<int>(k))) <= 0.0f)
          image.data[g.index(i, j, k)] = kSolid;
}

}  // namespace shearperm::voxel
