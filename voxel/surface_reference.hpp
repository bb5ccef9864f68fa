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

#include <nlohmann/json.hpp>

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

struct VolumeEstimate {
  double volume = 0;          // [m³]
  double std_error = 0;       // [m³]: the binomial bound sqrt(p (1 - p) / N) |box|, above the stratified error
  std::int64_t samples = 0;
};

/// Volume of the union of the balls inside `clip`, by stratified sampling: the box cut into
/// `strata_per_axis`³ cells with one uniform point in each; deterministic for a seed. `spheres`
/// must already hold the periodic copies that meet the box. Throws InputError for a box of no
/// volume or strata_per_axis < 1.
VolumeEstimate union_volume_monte_carlo(const std::vector<Sphere>& spheres, const Box& clip, int strata_per_axis, std::uint64_t seed);

/// The pore measures of a cell taken from its spheres instead of an image: the exact-geometry
/// counterparts of morph's porosity, surface area and S/V (the union's surface inside the box over
/// the pore volume of the same box).
struct SpherePoreMeasures {
  double porosity = 0, porosity_std_error = 0;
  double surface_area = 0, surface_area_std_error = 0;  // [m²]
  double pore_volume = 0;                                // [m³]
  double surface_to_pore_volume = 0, surface_to_pore_volume_std_error = 0;  // [1/m]
};
SpherePoreMeasures sphere_pore_measures(const std::vector<Sphere>& spheres, const Box& clip, std::int64_t samples_per_sphere,
                                        int strata_per_axis, std::uint64_t seed);
/// Its keys as the campaign stores them (SI units): porosity, surface_area, pore_volume,
/// surface_to_pore_volume and their *_std_error.
nlohmann::json to_json(const SpherePoreMeasures& m);

/// The box over which the Crofton estimate of an image with voxel size dx measures surface: the
/// convex hull of the voxel centres, `box` shrunk by dx/2 on every side.
Box voxel_centre_hull(const Box& box, double dx);

}  // namespace shearperm::voxel
