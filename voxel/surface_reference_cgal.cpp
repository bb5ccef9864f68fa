// The only translation unit that includes CGAL (40-60 s to compile).
#include "voxel/surface_reference.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>

#ifdef SHEARPERM_HAVE_CGAL
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/clip.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/copy_face_graph.h>
#include <CGAL/Skin_surface_traits_3.h>
#include <CGAL/Union_of_balls_3.h>
#include <CGAL/mesh_union_of_balls_3.h>
#include <CGAL/subdivide_union_of_balls_mesh_3.h>
#endif

namespace shearperm::voxel {

bool cgal_available() {
#ifdef SHEARPERM_HAVE_CGAL
  return true;
#else
  return false;
#endif
}

SurfaceEstimate union_surface_area_cgal(const std::vector<Sphere>& spheres, const Box& clip, int subdivisions) {
#ifndef SHEARPERM_HAVE_CGAL
  (void)spheres, (void)clip, (void)subdivisions;
  throw RuntimeError("this build has no CGAL; reconfigure with -DSHEARPERM_WITH_CGAL=ON");
#else
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Polyhedron = CGAL::Polyhedron_3<K>;
  using Mesh = CGAL::Surface_mesh<K::Point_3>;
  namespace PMP = CGAL::Polygon_mesh_processing;
  if (subdivisions < 1) throw InputError("CGAL surface reference needs subdivisions >= 1 (two levels for extrapolation)");
  if (spheres.empty()) return {};

  // work in units of the largest radius: keeps CGAL's filtered predicates away from tiny numbers
  double scale = 0;
  for (const Sphere& s : spheres) scale = std::max(scale, s.r);
  std::vector<K::Weighted_point_3> balls;
  balls.reserve(spheres.size());
  for (const Sphere& s : spheres)
    balls.emplace_back(K::Point_3(s.x / scale, s.y / scale, s.z / scale), (s.r / scale) * (s.r / scale));

  const CGAL::Union_of_balls_3<CGAL::Skin_surface_traits_3<K>> union_of_balls(balls.begin(), balls.end());
  Polyhedron union_mesh;
  CGAL::mesh_union_of_balls_3(union_of_balls, union_mesh);
  CGAL::subdivide_union_of_balls_mesh_3(union_of_balls, union_mesh, subdivisions - 1);

  const K::Iso_cuboid_3 box(K::Point_3(clip.lo[0] / scale, clip.lo[1] / scale, clip.lo[2] / scale),
                            K::Point_3(clip.hi[0] / scale, clip.hi[1] / scale, clip.hi[2] / scale));
  const auto clipped_area = [&](std::int64_t& faces) {
    Mesh mesh;
    CGAL::copy_face_graph(union_mesh, mesh);
    // clip_volume(false): keep only the part of the surface inside the box, no caps on the box faces
    if (!PMP::clip(mesh, box, CGAL::parameters::clip_volume(false)))
      throw RuntimeError("CGAL could not clip the union-of-balls mesh to the box");
    faces = static_cast<std::int64_t>(mesh.number_of_faces());
    return CGAL::to_double(PMP::area(mesh)) * scale * scale;
  };
  SurfaceEstimate est;
  est.area_coarse = clipped_area(est.elements);
  CGAL::subdivide_union_of_balls_mesh_3(union_of_balls, union_mesh, 1);
  est.area_mesh = clipped_area(est.elements);
  est.area = est.area_mesh + (est.area_mesh - est.area_coarse) / 3.0;
  est.std_error = std::abs(est.area_mesh - est.area_coarse) / 3.0;
  return est;
#endif
}

}  // namespace shearperm::voxel
