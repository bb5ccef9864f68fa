#include "shear/grains_io.hpp"

#include "core/error.hpp"

namespace shearperm::shear {

voxel::Packing packing_of(const dem::World& w) {
  voxel::Packing out;
  const PeriodicBox& b = w.box();
  out.box = voxel::Box{{b.lo[0], b.lo[1], b.lo[2]}, {b.hi[0], b.hi[1], b.hi[2]}};
  out.periodic = {true, true, true};
  for (std::size_t id = 0; id < w.particles().size(); ++id) {
    const std::size_t i = w.index_of(id);
    const dem::Vec3& x = w.particles().position[i];
    out.spheres.push_back({x[0], x[1], x[2], w.particles().radius[i]});
  }
  return out;
}

std::pair<dem::Particles, PeriodicBox> read_compacted(const std::filesystem::path& path, const dem::ShearScene& sc) {
  const voxel::Packing pk = voxel::read_particles_csv(path);
  if (!pk.box) throw InputError(path.string(), 0, "no '# box:' line", "delete the run directory to start afresh");
  dem::Particles p;
  for (const voxel::Sphere& s : pk.spheres) p.add(dem::Vec3(s.x, s.y, s.z), s.r, 0, sc.material.density);
  PeriodicBox cell;
  cell.lo = dem::Vec3(pk.box->lo[0], pk.box->lo[1], pk.box->lo[2]);
  cell.hi = dem::Vec3(pk.box->hi[0], pk.box->hi[1], pk.box->hi[2]);
  cell.periodic = {true, true, true};
  return {p, cell};
}

}  // namespace shearperm::shear
