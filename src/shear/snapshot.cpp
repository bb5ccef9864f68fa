// The shear's snapshots (RUN/snapshots/, docs/formats.md): the grains (17 digits: read back bit for
// bit), a .vtp of them for ParaView and the contacts, each written atomically; and the reader the
// micro stage uses.
#include "shear/snapshot.hpp"

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "core/csv_table.hpp"
#include "core/error.hpp"
#include "core/parse.hpp"

namespace shearperm::shear {

namespace fs = std::filesystem;

void write_snapshot(const RunDir& run, const dem::SimpleShear& s, double label, double d50) {
  std::filesystem::create_directories(run.snapshots());
  const dem::World& w = s.world();
  const dem::Particles& p = w.particles();
  const PeriodicBox& box = w.box();
  const std::string meta = fmt::format(
      "# box: {:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n# periodic: xz\n# strain: {:.17g}\n# nominal_strain: {:.3f}\n"
      "# bottom_face: {:.17g}\n# top_face: {:.17g}\n# initial_height: {:.17g}\n# d50: {:.17g}\n# vertical_stress: {:.17g}\n# time: {:.17g}\n",
      box.lo[0], box.lo[1] - 0.5 * d50, box.lo[2], box.hi[0], s.top_face() + s.settings().platen_thickness + 0.5 * d50, box.hi[2], s.strain(), label,
      s.bottom_face(), s.top_face(), s.initial_height(), d50, s.settings().vertical_stress, w.time());
  write_file_atomic(run.snapshot(label), [&](std::ostream& os) {
    os << meta << "id,x,y,z,r,vx,vy,vz,wx,wy,wz,rot_x,rot_y,rot_z,platen\n";
    for (std::size_t id = 0; id < p.size(); ++id) {
      const std::size_t i = w.index_of(id);
      const dem::Vec3 v = w.synchronized_velocity(i), om = w.synchronized_angular_velocity(i), x = p.position[i], r = p.rotation[i];
      os << fmt::format("{},{:.17g},{:.17g},{:.17g},{:.17g},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{}\n", id, x[0], x[1], x[2],
                        p.radius[i], v[0], v[1], v[2], om[0], om[1], om[2], r[0], r[1], r[2], static_cast<int>(s.platen_of(id)));
    }
  });
  write_file_atomic(run.snapshot_vtp(label), [&](std::ostream& os) {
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
  write_file_atomic(run.contacts(label), [&](std::ostream& os) {
    // force on j = fn + ft; branch from the centre of i to the (periodic image of the) centre of j
    os << meta << "i,j,branch_x,branch_y,branch_z,fn_x,fn_y,fn_z,ft_x,ft_y,ft_z,sliding\n";
    for (const dem::World::Contact& c : w.contacts()) {
      const dem::Vec3 n = c.branch.normalized(), fn = c.normal_force * n, ft = c.force_on_j - fn;
      os << fmt::format("{},{},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{}\n", c.i, c.j, c.branch[0], c.branch[1], c.branch[2], fn[0],
                        fn[1], fn[2], ft[0], ft[1], ft[2], c.sliding ? 1 : 0);
    }
  });
}

micro::ShearState read_snapshot(const RunDir& run, double label) {
  const fs::path path = run.snapshot(label), contacts_path = run.contacts(label);
  if (!fs::exists(path)) throw InputError(path.string(), 0, "no snapshot at this strain", "shear further or choose --from/--to among the snapshots");
  if (!fs::exists(contacts_path)) throw InputError(contacts_path.string(), 0, "missing beside its grain snapshot", "rerun `shearperm shear` into a fresh run directory");
  const CsvTable grains = read_csv_table(path), contacts = read_csv_table(contacts_path);
  micro::ShearState s;
  s.strain = grains.number("strain"), s.bottom = grains.number("bottom_face"), s.top = grains.number("top_face");
  s.d50 = grains.number("d50"), s.stress = grains.number("vertical_stress");
  const auto b = parse_double_list<6>(grains.metadata.at("box"), ',', SourcePos{path.string(), 0}, "box");
  s.box.lo = Eigen::Vector3d(b[0], b[1], b[2]), s.box.hi = Eigen::Vector3d(b[3], b[4], b[5]);
  s.box.periodic = {true, false, true};
  const auto &x = grains.column("x"), &y = grains.column("y"), &z = grains.column("z");
  for (std::size_t g = 0; g < grains.rows(); ++g) s.position.emplace_back(x[g], y[g], z[g]);
  s.radius = grains.column("r"), s.rotation_z = grains.column("rot_z"), s.platen = grains.column("platen");
  const auto &ci = contacts.column("i"), &cj = contacts.column("j");
  const auto &lx = contacts.column("branch_x"), &ly = contacts.column("branch_y"), &lz = contacts.column("branch_z");
  const auto &fnx = contacts.column("fn_x"), &fny = contacts.column("fn_y"), &fnz = contacts.column("fn_z");
  const auto &ftx = contacts.column("ft_x"), &fty = contacts.column("ft_y"), &ftz = contacts.column("ft_z");
  for (std::size_t k = 0; k < contacts.rows(); ++k) {
    const auto i = static_cast<std::size_t>(ci[k]), j = static_cast<std::size_t>(cj[k]);
    if (i >= s.position.size() || j >= s.position.size())
      throw InputError(contacts_path.string(), 0, "a contact names a grain the snapshot lacks", "rerun `shearperm shear` into a fresh run directory");
    s.contacts.push_back({i, j, Eigen::Vector3d(lx[k], ly[k], lz[k]), Eigen::Vector3d(fnx[k] + ftx[k], fny[k] + fty[k], fnz[k] + ftz[k])});
  }
  return s;
}

}  // namespace shearperm::shear
