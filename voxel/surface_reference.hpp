#pragma once
// Reference values of the surface area of a union of balls clipped to a box, for charting the bias
// of the voxel Crofton estimate (crofton_surface.hpp) against resolution. Two independent methods:
//  - CGAL: the union of the balls meshed (Skin_surface_3 Union_of_balls_3 +
//    make_union_of_balls_mesh_3, then subdivision onto the exact surface), clipped to the box with
//    Polygon_mesh_processing::clip and measured with Polygon_mesh_processing::area; the inscribed
//    mesh underestimates the area by O(h²), so more subdivisions converge from below;
//  - Monte Carlo: uniform points on every sphere surface; a point counts when it lies in the box and
//    in no other ball; area = Σ 4πr² · (fraction counted), with its standard error.
// The surface on the faces of the box (the cut through grains) is not counted, as in the image.
#include <cstdint>
#include <vector>

#include "voxel/geometry.hpp"

namespace shearperm::voxel {

struct SurfaceEstimate {
  double area = 0;       // [m²]
  double std_error = 0;  // [m²]: Monte Carlo's standard error; CGAL's Richardson correction |A_k - A_(k-1)|/3
  std::int64_t elements = 0;  // triangles (CGAL) or sample points (Monte Carlo)
  double area_coarse = 0;     // CGAL only: the mesh area one subdivision coarser
  double area_mesh = 0;       // CGAL only: the mesh area at the requested subdivisions
};

/// Monte-Carlo estimate with `samples_per_sphere` points on each sphere; deterministic for a seed.
/// `spheres` must already hold the periodic copies that meet the box.
SurfaceEstimate union_surface_area_monte_carlo(const std::vector<Sphere>& spheres, const Box& clip,
                                               std::int64_t samples_per_sphere, std::uint64_t seed);

/// CGAL mesh estimate: the clipped mesh area after `subdivisions` >= 1 refinement steps (each
/// quadruples the triangles and halves h) and one step fewer; `area` is their Richardson
/// extrapolation A_k + (A_k - A_(k-1))/3 for the O(h²) error of an inscribed mesh.
/// Throws RuntimeError if this build has no CGAL or CGAL fails on the input, InputError for
/// subdivisions < 1.
SurfaceEstimate union_surface_area_cgal(const std::vector<Sphere>& spheres, const Box& clip, int subdivisions);

bool cgal_available();

/// The box over which the Crofton estimate of an image with voxel size dx measures surface: the
/// convex hull of the voxel centres, `box` shrunk by dx/2 on every side.
Box voxel_centre_hull(const Box& box, double dx);

}  // namespace shearperm::voxel
