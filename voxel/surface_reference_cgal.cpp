// The only translation unit that includes CGAL (40-60 s to compile).
#include "voxel/surface_reference.hpp"

#include "core/error.hpp"

#ifdef SHEARPERM_HAVE_CGAL
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/clip.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/copy_face_graph.h>
#include <CGAL/make_union_of_balls_3.h>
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
  if (spheres.empty()) return {};

  // work in units of the largest radius: keeps CGAL's filtered predicates away from tiny numbers
  double scale = 0;
  for (const Sphere& s : spheres) scale = std::max(scale, s.r);
  std::vector<K::Weighted_point_3> balls;
  balls.reserve(spheres.size());
  for (const Sphere& s : spheres)
    balls.emplace_back(K::Point_3(s.x / scale, s.y / scale, s.z / scale), (s.r / scale) * (s.r / scale));

  Polyhedron union_mesh;
  CGAL::make_union_of_balls_mesh_3(union_mesh, balls.begin(), balls.end(), subdivisions);
  Mesh mesh;
  CGAL::copy_face_graph(union_mesh, mesh);

  const K::Iso_cuboid_3 box(K::Point_3(clip.lo[0] / scale, clip.lo[1] / scale, clip.lo[2] / scale),
                            K::Point_3(clip.hi[0] / scale, clip.hi[1] / scale, clip.hi[2] / scale));
  // clip_volume(false): keep only the part of the surface inside the box, no caps on the box faces
  if (!PMP::clip(mesh, box, CGAL::parameters::clip_volume(false)))
    throw RuntimeError("CGAL could not clip the union-of-balls mesh to the box");
  SurfaceEstimate est;
  est.area = CGAL::to_double(PMP::area(mesh)) * scale * scale;
  est.elements = static_cast<std::int64_t>(mesh.number_of_faces());
  return est;
#endif
}

}  // namespace shearperm::voxel
