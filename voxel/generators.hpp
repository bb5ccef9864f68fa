#pragma once
// Generators of sphere packings and simple shapes with known measures; they double as test and
// benchmark inputs for the voxelizers and the morphology (as PoreSpy's generators do), but unlike
// PoreSpy's they keep centres and radii exact instead of rounding them to whole voxels.
#include <array>
#include <cstdint>
#include <vector>

#include "voxel/image.hpp"

namespace shearperm::voxel {

/// Simple cubic array of `per_side`³ spheres of radius r in `cell`, centres at (i+½)·a from lo
/// (a = cell edge / per_side; touching when r = a/2).
std::vector<Sphere> simple_cubic_array(const Box& cell, int per_side, double radius);

/// `count` spheres with radii uniform in [rmin, rmax] and centres uniform in `region` (overlaps
/// allowed); deterministic for a seed.
std::vector<Sphere> random_spheres(const Box& region, int count, double rmin, double rmax, std::uint64_t seed);

/// A dense random packing standing in for a DEM assembly until the DEM exists: grain diameters
/// log-normal by volume (median d50, log-standard deviation sigma_ln; the paper's Fig. 1 PSD,
/// D10 = 0.754 D50 and Cu = 1.4, gives sigma_ln = 0.22), centres placed at random in the fully
/// periodic `cell`, then overlaps relaxed by repeated pairwise separation (min image) until the
/// largest overlap is below `overlap_tol`·r or `max_sweeps` is reached.
struct DenseRandomSpec {
  Box cell;
  double porosity = 0.37;
  double d50 = 1e-3;
  double sigma_ln = 0.22;
  double overlap_tol = 1e-3;
  int max_sweeps = 3000;
  std::uint64_t seed = 1;
};
struct DenseRandomPacking {
  std::vector<Sphere> spheres;   // centres wrapped into the cell
  double max_overlap_ratio = 0;  // largest overlap / smaller radius left after relaxation
  int sweeps = 0;
};
DenseRandomPacking dense_random_packing(const DenseRandomSpec& spec);

// ---- images of shapes with known topology (value `inside` in the shape, `outside` elsewhere) ----

/// Ball: voxel centres within r of c.
Image ball_image(const VoxelGrid& grid, std::array<double, 3> c, double r, std::uint8_t inside, std::uint8_t outside);

/// Solid torus around the z axis through c: major radius R, minor radius a.
Image torus_image(const VoxelGrid& grid, std::array<double, 3> c, double R, double a, std::uint8_t inside,
                  std::uint8_t outside);

/// Spherical shell r_in < |x - c| <= r_out.
Image shell_image(const VoxelGrid& grid, std::array<double, 3> c, double r_in, double r_out, std::uint8_t inside,
                  std::uint8_t outside);

}  // namespace shearperm::voxel
