#include "shear_output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "micro/slab_porosity.hpp"
#include "micro/stress.hpp"

namespace shearperm::app {
namespace {

bool free_grain(const dem::SimpleShear& s, int original) { return s.platen_of(static_cast<std::size_t>(original)) == dem::Platen::none; }

}  // namespace

ShearMeasures measure(const dem::SimpleShear& s) {
  const dem::World& w = s.world();
  ShearMeasures m;
  std::vector<micro::ContactForce> forces;
  std::size_t free_ends = 0, sliding = 0;
  const dem::Particles& grains = w.particles();
  for (const dem::World::Contact& c : w.contacts()) {
    // Eq. 3 summed grain by grain over the free grains (Bagi 1996): each grain's share of the branch
    // runs from its centre to the contact point; a free-free pair adds up to the whole branch, a
    // grain-platen pair adds only the free grain's part (the platens lie outside V_Ω)
    const double ri = grains.radius[w.index_of(static_cast<std::size_t>(c.i))], rj = grains.radius[w.index_of(static_cast<std::size_t>(c.j))];
    const double share = (free_grain(s, c.i) ? ri : 0.0) / (ri + rj) + (free_grain(s, c.j) ? rj : 0.0) / (ri + rj);
    forces.push_back({share * c.branch, c.force_on_j});
    free_ends += static_cast<std::size_t>(free_grain(s, c.i)) + static_cast<std::size_t>(free_grain(s, c.j));
    sliding += c.sliding;
  }
  m.contacts = forces.size();
  m.stress = micro::contact_stress(forces, s.area() * s.height());
  m.mean_stress = micro::mean_stress(m.stress);
  m.stress_ratio = m.stress(1, 1) != 0 ? -m.stress(0, 1) / m.stress(1, 1) : 0.0;
  m.sliding_fraction = forces.empty() ? 0.0 : static_cast<double>(sliding) / static_cast<double>(forces.size());
  m.coordination = s.free_grains() > 0 ? static_cast<double>(free_ends) / static_cast<double>(s.free_grains()) : 0.0;
  std::vector<micro::Sphere> spheres;
  const dem::Particles& p = grains;
  for (std::size_t i = 0; i < p.size(); ++i) spheres.push_back({p.position[i], p.radius[i]});
  m.porosity = micro::slab_porosity(spheres, 1, s.bottom_face(), s.top_face(), 1, s.area(), w.box()).front();
  return m;
}

void IntervalMean::add(const ShearMeasures& m) {
  sum.stress += m.stress, sum.porosity += m.porosity, sum.coordination += m.coordination, sum.sliding_fraction += m.sliding_fraction;
  sum.contacts += m.contacts;
  ++samples;
}

void IntervalMean::add_platen(double normal, double shear) { platen_normal += normal, platen_shear += shear, ++platen_samples; }

ShearMeasures IntervalMean::mean() const {
  ShearMeasures m;
  const double n = static_cast<double>(std::max(1L, samples));
  m.stress = sum.stress / n, m.porosity = sum.porosity / n, m.coordination = sum.coordination / n, m.sliding_fraction = sum.sliding_fraction / n;
  m.contacts = static_cast<std::size_t>(std::lround(static_cast<double>(sum.contacts) / n));
  m.mean_stress = micro::mean_stress(m.stress);
  m.stress_ratio = m.stress(1, 1) != 0 ? -m.stress(0, 1) / m.stress(1, 1) : 0.0;
  return m;
}

std::string history_header() {
  return "step,time,strain,height,volumetric_strain,sigma_xx,sigma_yy,sigma_zz,sigma_xy,sigma_xz,sigma_yz,mean_stress,stress_ratio,"
         "friction_angle_deg,platen_sigma_yy,platen_sigma_xy,porosity,coordination,sliding_fraction,contacts,kinetic,elastic,friction,"
         "viscous,mass_damping,external_work,energy_balance,wall_s\n";
}

std::string history_row(const dem::SimpleShear& s, IntervalMean& interval, double wall_s) {
  if (interval.samples == 0) interval.add(measure(s));
  if (interval.platen_samples == 0) interval.add_platen(s.platen_normal_stress(), s.platen_shear_stress());
  const ShearMeasures m = interval.mean();
  const double platen_normal = interval.platen_normal / static_cast<double>(interval.platen_samples);
  const double platen_shear = interval.platen_shear / static_cast<double>(interval.platen_samples);
  interval = IntervalMean{};
  const dem::World& w = s.world();
  const dem::Energy e = w.energy();
  const Eigen::Matrix3d& st = m.stress;
  // volumetric strain of the cell: x and z fixed, so ε_v = ΔH / H0 (dilation positive)
  return fmt::format("{},{:.9e},{:.9e},{:.9e},{:.9e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.4f},{:.6e},{:.6e},{:.6e},{:.5f},{:.5f},{},"
                     "{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.3f}\n",
                     w.steps(), w.time(), s.strain(), s.height(), s.height() / s.initial_height() - 1, st(0, 0), st(1, 1), st(2, 2), st(0, 1),
                     st(0, 2), st(1, 2), m.mean_stress, m.stress_ratio, std::atan(m.stress_ratio) * 180 / M_PI, platen_normal,
                     platen_shear, m.porosity, m.coordination, m.sliding_fraction, m.contacts, e.kinetic, e.elastic, e.friction,
                     e.viscous, e.mass_damping, e.external_work, e.balance(), wall_s);
}

std::filesystem::path snapshot_path(const std::filesystem::path& run_dir, const std::string& kind, double strain, const std::string& ext) {
  return run_dir / "snapshots" / fmt::format("{}_{:.3f}.{}", kind, strain, ext);
}

void write_snapshot(const std::filesystem::path& run_dir, const dem::SimpleShear& s, double label, double d50) {
  std::filesystem::create_directories(run_dir / "snapshots");
  const dem::World& w = s.world();
  const dem::Particles& p = w.particles();
  const PeriodicBox& box = w.box();
  const std::string meta = fmt::format(
      "# box: {:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n# periodic: xz\n# strain: {:.17g}\n# nominal_strain: {:.3f}\n"
      "# bottom_face: {:.17g}\n# top_face: {:.17g}\n# initial_height: {:.17g}\n# d50: {:.17g}\n# vertical_stress: {:.17g}\n# time: {:.17g}\n",
      box.lo[0], box.lo[1] - 0.5 * d50, box.lo[2], box.hi[0], s.top_face() + s.settings().platen_thickness + 0.5 * d50, box.hi[2], s.strain(), label,
      s.bottom_face(), s.top_face(), s.initial_height(), d50, s.settings().vertical_stress, w.time());
  write_file_atomic(snapshot_path(run_dir, "strain", label, "csv"), [&](std::ostream& os) {
    os << meta << "id,x,y,z,r,vx,vy,vz,wx,wy,wz,rot_x,rot_y,rot_z,platen\n";
    for (std::size_t id = 0; id < p.size(); ++id) {
      const std::size_t i = w.index_of(id);
      const dem::Vec3 v = w.synchronized_velocity(i), om = w.synchronized_angular_velocity(i), x = p.position[i], r = p.rotation[i];
      os << fmt::format("{},{:.17g},{:.17g},{:.17g},{:.17g},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{}\n", id, x[0], x[1], x[2],
                        p.radius[i], v[0], v[1], v[2], om[0], om[1], om[2], r[0], r[1], r[2], static_cast<int>(s.platen_of(id)));
    }
  });
  write_file_atomic(snapshot_path(run_dir, "strain", label, "vtp"), [&](std::ostream& os) {
    // VTK XML PolyData, ASCII: points plus per-point radius, id, platen, velocity and rotation
    os << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n";
    os << fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n", p.size());
    os << "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (std::size_t id = 0; id < p.size(); ++id) {
      const dem::Vec3& x = p.position[w.index_of(id)];
      os << fmt::format("{:.9e} {:.9e} {:.9e}\n", x[0], x[1], x[2]);
    }
    os << "</DataArray></Points>\n<PointData Scalars=\"radius\">\n<DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">\n";
    for (std::size_t id = 0; id < p.size(); ++id) os << fmt::format("{:.9e}\n", p.radius[w.index_of(id)]);
    os << "</DataArray>\n<DataArray type=\"Int32\" Name=\"id\" format=\"ascii\">\n";
    for (std::size_t id = 0; id < p.size(); ++id) os << id << "\n";
    os << "</DataArray>\n<DataArray type=\"Int32\" Name=\"platen\" format=\"ascii\">\n";
    for (std::size_t id = 0; id < p.size(); ++id) os << static_cast<int>(s.platen_of(id)) << "\n";
    for (const char* name : {"velocity", "rotation"}) {
      os << fmt::format("</DataArray>\n<DataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"3\" format=\"ascii\">\n", name);
      for (std::size_t id = 0; id < p.size(); ++id) {
        const std::size_t i = w.index_of(id);
        const dem::Vec3 v = name[0] == 'v' ? w.synchronized_velocity(i) : p.rotation[i];
        os << fmt::format("{:.6e} {:.6e} {:.6e}\n", v[0], v[1], v[2]);
      }
    }
    os << "</DataArray>\n</PointData>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  });
  write_file_atomic(snapshot_path(run_dir, "contacts", label, "csv"), [&](std::ostream& os) {
    // force on j = fn + ft; branch from the centre of i to the (periodic image of the) centre of j
    os << meta << "i,j,branch_x,branch_y,branch_z,fn_x,fn_y,fn_z,ft_x,ft_y,ft_z,sliding\n";
    for (const dem::World::Contact& c : w.contacts()) {
      const dem::Vec3 n = c.branch.normalized(), fn = c.normal_force * n, ft = c.force_on_j - fn;
      os << fmt::format("{},{},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{}\n", c.i, c.j, c.branch[0], c.branch[1], c.branch[2], fn[0],
                        fn[1], fn[2], ft[0], ft[1], ft[2], c.sliding ? 1 : 0);
    }
  });
}

}  // namespace shearperm::app
