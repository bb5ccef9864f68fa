// The three voxelizers against each other and against the voxel-centre rule evaluated by brute force.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "voxel/generators.hpp"
#include "voxel/periodic_images.hpp"
#include "voxel/voxelize.hpp"

using namespace shearperm::voxel;

namespace {

/// Every voxel tested against every sphere: the definition in docs/formats.md, no ranges, no pruning.
Image brute_force(const std::vector<Sphere>& spheres, const VoxelGrid& g) {
  Image img(g);
  for (std::int64_t k = 0; k < g.n[2]; ++k)
    for (std::int64_t j = 0; j < g.n[1]; ++j)
      for (std::int64_t i = 0; i < g.n[0]; ++i)
        for (const Sphere& s : spheres) {
          const double dx = g.centre(0, i) - s.x, dy = g.centre(1, j) - s.y, dz = g.centre(2, k) - s.z;
          if ((dx * dx + dy * dy) + dz * dz <= s.r * s.r) {
            img.at(i, j, k) = kSolid;
            break;
          }
        }
  return img;
}

VoxelizeSpec spec_for(const Box& box, double dx, VoxelMethod m) {
  VoxelizeSpec s;
  s.box = box;
  s.dx = dx;
  s.method = m;
  return s;
}

const Box kBox{{0, 0, 0}, {2e-3, 1.5e-3, 1e-3}};
constexpr double kDx = 5e-5;

}  // namespace

// Polydisperse spheres from 0.3 to 12 voxels in radius, a quarter of their centres outside the box.
TEST(Voxelizers, SeedfillEqualsRasterEqualsBruteForceOnClippedSpheres) {
  for (std::uint64_t seed : {1, 2, 3}) {
    Box region = kBox;
    for (int a = 0; a < 3; ++a) region.lo[a] -= 3e-4, region.hi[a] += 3e-4;
    const auto spheres = random_spheres(region, 120, 0.3 * kDx, 12 * kDx, seed);
    const Image seedfill = voxelize(spheres, spec_for(kBox, kDx, VoxelMethod::seedfill));
    const Image raster = voxelize(spheres, spec_for(kBox, kDx, VoxelMethod::raster));
    const Image reference = brute_force(spheres, seedfill.grid);
    EXPECT_EQ(count_differences(seedfill, reference), 0u) << "seed " << seed;
    EXPECT_EQ(count_differences(raster, reference), 0u) << "seed " << seed;
  }
}

TEST(Voxelizers, SeedfillEqualsRasterOnPeriodicPacking) {
  const Box cell{{0, 0, 0}, {2e-3, 2e-3, 2e-3}};
  const auto spheres = random_spheres(cell, 150, 0.5 * kDx, 8 * kDx, 11);
  for (const Box& box : {cell, Box{{-3e-4, 2e-4, 1e-4}, {1.7e-3, 2.4e-3, 2.6e-3}}}) {  // the cell, and a box across its faces
    VoxelizeSpec s = spec_for(box, kDx, VoxelMethod::seedfill);
    s.periodic = {true, false, true};
    s.cell = cell;
    const Image seedfill = voxelize(spheres, s);
    s.method = VoxelMethod::raster;
    const Image raster = voxelize(spheres, s);
    EXPECT_EQ(count_differences(seedfill, raster), 0u);
    const Image reference = brute_force(spheres_meeting_box(spheres, box, s.periodic, cell), seedfill.grid);
    EXPECT_EQ(count_differences(raster, reference), 0u);
  }
}

// A sphere crossing the x = x1 face of a periodic cell appears at x = x0, as an explicit copy would.
TEST(Voxelizers, PeriodicFaceCrossingEqualsExplicitCopy) {
  const Box cell{{0, 0, 0}, {1e-3, 1e-3, 1e-3}};
  const Sphere s{0.95e-3, 0.5e-3, 0.02e-3, 0.2e-3};  // crosses x = 1 mm and z = 0
  VoxelizeSpec periodic = spec_for(cell, kDx, VoxelMethod::seedfill);
  periodic.periodic = {true, true, true};
  periodic.cell = cell;
  const Image wrapped = voxelize({s}, periodic);
  std::vector<Sphere> copies;
  for (double sx : {-1e-3, 0.0})
    for (double sz : {0.0, 1e-3}) copies.push_back({s.x + sx, s.y, s.z + sz, s.r});
  const Image explicit_copies = voxelize(copies, spec_for(cell, kDx, VoxelMethod::raster));
  EXPECT_EQ(count_differences(wrapped, explicit_copies), 0u);
  EXPECT_EQ(wrapped.at(0, 10, 0), kSolid);  // the part that wrapped round to the low faces
}

// The paper's recursive sketch seeds at the centre voxel and stops at already-solid voxels.
TEST(Voxelizers, SeedfillHandlesWhatThePaperSketchMisses) {
  // centre outside the box: only a cap is inside
  const Image cap = voxelize({Sphere{-1e-4, 5e-4, 5e-4, 3e-4}}, spec_for(kBox, kDx, VoxelMethod::seedfill));
  EXPECT_GT(std::count(cap.data.begin(), cap.data.end(), kSolid), 100);
  EXPECT_EQ(count_differences(cap, brute_force({Sphere{-1e-4, 5e-4, 5e-4, 3e-4}}, cap.grid)), 0u);
  // a sphere smaller than a voxel centred on a voxel corner: no centre voxel to seed from; the 8
  // voxels round the corner are solid when r exceeds their centre distance sqrt(3)/2 dx, none otherwise
  const Sphere corner{10 * kDx, 10 * kDx, 10 * kDx, 0.9 * kDx};
  const Image eight = voxelize({corner}, spec_for(kBox, kDx, VoxelMethod::seedfill));
  EXPECT_EQ(std::count(eight.data.begin(), eight.data.end(), kSolid), 8);
  EXPECT_EQ(eight.at(9, 9, 9), kSolid);
  EXPECT_EQ(eight.at(10, 10, 10), kSolid);
  const Image none = voxelize({Sphere{corner.x, corner.y, corner.z, 0.85 * kDx}}, spec_for(kBox, kDx, VoxelMethod::seedfill));
  EXPECT_EQ(std::count(none.data.begin(), none.data.end(), kSolid), 0);
  // a sphere mostly inside an earlier one: the fill passes through the earlier sphere's voxels
  const std::vector<Sphere> nested{{1e-3, 7.5e-4, 5e-4, 3e-4}, {1.25e-3, 7.5e-4, 5e-4, 1e-4}};
  const Image both = voxelize(nested, spec_for(kBox, kDx, VoxelMethod::seedfill));
  EXPECT_EQ(count_differences(both, brute_force(nested, both.grid)), 0u);
}

TEST(Voxelizers, SolidVolumeOfABallConvergesToFourThirdsPiRCubed) {
  double first_error = 0, error = 0;
  for (double r_vox : {4.0, 8.0, 16.0, 32.0}) {
    const double r = r_vox * kDx;
    const Box box{{0, 0, 0}, {(2 * r_vox + 4) * kDx, (2 * r_vox + 4) * kDx, (2 * r_vox + 4) * kDx}};
    const Image img = voxelize({Sphere{box.hi[0] / 2 + 0.13 * kDx, box.hi[1] / 2 + 0.29 * kDx, box.hi[2] / 2 + 0.41 * kDx, r}},
                               spec_for(box, kDx, VoxelMethod::raster));
    const double volume = static_cast<double>(std::count(img.data.begin(), img.data.end(), kSolid)) * img.grid.voxel_volume();
    error = std::abs(volume / (4.0 / 3.0 * std::numbers::pi * r * r * r) - 1);
    EXPECT_LT(error, 3.0 / (r_vox * r_vox)) << "r = " << r_vox << " voxels";  // lattice-point error ~ r^-2 or better
    if (first_error == 0) first_error = error;
  }
  EXPECT_LT(error, first_error);
}

// The README's "0 voxels differ": OpenVDB's level set, read at the voxel centres, is the raster's
// voxel-centre rule voxel for voxel.
TEST(Voxelizers, OpenVdbAgreesVoxelForVoxel) {
  if (!openvdb_available()) GTEST_SKIP() << "built without OpenVDB";
  const Box cell{{0, 0, 0}, {4e-3, 4e-3, 4e-3}};
  DenseRandomSpec dense;
  dense.cell = cell;
  dense.seed = 5;
  const auto packing = dense_random_packing(dense);
  VoxelizeSpec s = spec_for(cell, kDx, VoxelMethod::raster);
  s.periodic = {true, true, true};
  s.cell = cell;
  const Image raster = voxelize(packing.spheres, s);
  s.method = VoxelMethod::openvdb;
  const Image vdb = voxelize(packing.spheres, s);
  const std::size_t differ = count_differences(raster, vdb);
  std::printf("[ OpenVDB ] %zu of %zu voxels differ from the voxel-centre rule (%.2e)\n", differ, raster.data.size(),
              static_cast<double>(differ) / static_cast<double>(raster.data.size()));
  EXPECT_EQ(differ, 0u);
  // spheres below OpenVDB's default Rmin of 1.5 voxels must not be dropped
  Box small{{0, 0, 0}, {1e-3, 1e-3, 1e-3}};
  const auto tiny = random_spheres(small, 40, 0.6 * kDx, 1.4 * kDx, 3);
  const Image tiny_raster = voxelize(tiny, spec_for(small, kDx, VoxelMethod::raster));
  const Image tiny_vdb = voxelize(tiny, spec_for(small, kDx, VoxelMethod::openvdb));
  std::printf("[ OpenVDB ] small spheres: %zu of %lld solid voxels differ\n", count_differences(tiny_raster, tiny_vdb),
              static_cast<long long>(std::count(tiny_raster.data.begin(), tiny_raster.data.end(), kSolid)));
  EXPECT_EQ(count_differences(tiny_raster, tiny_vdb), 0u);
}

TEST(Voxelizers, RejectsBadGrids) {
  EXPECT_ANY_THROW(voxelize({}, spec_for(kBox, 0.0, VoxelMethod::raster)));
  EXPECT_ANY_THROW(voxelize({}, spec_for(kBox, 3e-4, VoxelMethod::raster)));  // 1.5 mm is 5 voxels, 1 mm is 3.33
  EXPECT_ANY_THROW(voxelize({}, spec_for(Box{{0, 0, 0}, {-1, 1, 1}}, kDx, VoxelMethod::raster)));
  VoxelizeSpec periodic_without_cell = spec_for(kBox, kDx, VoxelMethod::raster);
  periodic_without_cell.periodic = {true, false, false};
  EXPECT_ANY_THROW(voxelize({}, periodic_without_cell));
  EXPECT_ANY_THROW(parse_voxel_method("marching-cubes"));
}
