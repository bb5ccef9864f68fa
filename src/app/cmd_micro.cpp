// shearperm micro RUN/ [--from 0.10] [--to 0.12] [--slab W] [--cell S] [--bins N]
// The micro stage of a shear run (the paper's Sect. 3.1.2-3.1.3, Figs. 8-9): height profiles of
// porosity, shear strain increment, rotation increment and horizontal stress between two snapshots,
// the contact fabric inside and outside the band, the band's centre and thickness and the paper's
// 12 unit cells, written to RUN/profiles.csv, RUN/fabric.csv and RUN/band.json.
#include <cmath>
#include <algorithm>
#include <functional>
#include <limits>

#include <fmt/format.h>

#include "common.hpp"
#include "core/atomic_file.hpp"
#include "core/csv_table.hpp"
#include "core/error.hpp"
#include "core/parse.hpp"
#include "micro/fabric.hpp"
#include "micro/profiles.hpp"
#include "micro/shear_band.hpp"
#include "micro/slab_porosity.hpp"
#include "shear_output.hpp"

namespace shearperm::app {
namespace {

namespace fs = std::filesystem;

struct Snapshot {
  CsvTable grains, contacts;
  std::vector<Eigen::Vector3d> position;  // per grain, from the x, y, z columns
  std::vector<double> radius, rotation_z, platen;
  double strain = 0, bottom = 0, top = 0, d50 = 0, stress = 0;
  PeriodicBox box;
};

Snapshot read_snapshot(const fs::path& run, double label) {
  const fs::path path = snapshot_path(run, "strain", label, "csv");
  if (!fs::exists(path)) throw InputError(path.string(), 0, "no snapshot at this strain", "shear further or choose --from/--to among the snapshots");
  Snapshot s;
  s.grains = read_csv_table(path);
  s.contacts = read_csv_table(snapshot_path(run, "contacts", label, "csv"));
  s.strain = s.grains.number("strain"), s.bottom = s.grains.number("bottom_face"), s.top = s.grains.number("top_face");
  s.d50 = s.grains.number("d50"), s.stress = s.grains.number("vertical_stress");
  const auto b = parse_double_list<6>(s.grains.metadata.at("box"), ',', SourcePos{path.string(), 0}, "box");
  s.box.lo = Eigen::Vector3d(b[0], b[1], b[2]), s.box.hi = Eigen::Vector3d(b[3], b[4], b[5]);
  s.box.periodic = {true, false, true};
  const auto &x = s.grains.column("x"), &y = s.grains.column("y"), &z = s.grains.column("z");
  for (std::size_t g = 0; g < s.grains.rows(); ++g) s.position.emplace_back(x[g], y[g], z[g]);
  s.radius = s.grains.column("r"), s.rotation_z = s.grains.column("rot_z"), s.platen = s.grains.column("platen");
  return s;
}

struct Contacts {
  std::vector<micro::SlabContact> forces;
  std::vector<Eigen::Vector3d> normals;
};

/// The snapshot's contacts with the contact point's height (i's centre plus r_i/(r_i + r_j) of the branch).
Contacts contacts_of(const Snapshot& s) {
  Contacts out;
  const CsvTable& c = s.contacts;
  const auto &ci = c.column("i"), &cj = c.column("j"), &lx = c.column("branch_x"), &ly = c.column("branch_y"), &lz = c.column("branch_z");
  const auto &fnx = c.column("fn_x"), &fny = c.column("fn_y"), &fnz = c.column("fn_z");
  const auto &ftx = c.column("ft_x"), &fty = c.column("ft_y"), &ftz = c.column("ft_z");
  const auto& r = s.radius;
  for (std::size_t k = 0; k < c.rows(); ++k) {
    const auto i = static_cast<std::size_t>(ci[k]), j = static_cast<std::size_t>(cj[k]);
    const Eigen::Vector3d l(lx[k], ly[k], lz[k]), f(fnx[k] + ftx[k], fny[k] + fty[k], fnz[k] + ftz[k]);
    out.forces.push_back({{l, f}, s.position[i][1] + l[1] * r[i] / (r[i] + r[j])});
    out.normals.push_back(l.normalized());
  }
  return out;
}

/// The fabric and the Eq. 3 stress of the contacts whose point lies inside (or outside) [lo, hi].
nlohmann::json zone_fabric(const Contacts& c, double lo, double hi, bool inside, double lo_all, double hi_all, int bins, micro::PlaneFabric* out) {
  std::vector<Eigen::Vector3d> normals;
  std::vector<micro::ContactForce> forces;
  for (std::size_t k = 0; k < c.forces.size(); ++k) {
    const double y = c.forces[k].midpoint;
    if (y < lo_all || y > hi_all || ((y >= lo && y <= hi) != inside)) continue;
    normals.push_back(c.normals[k]), forces.push_back(c.forces[k].contact);
  }
  *out = micro::plane_fabric(normals, 0, 1, bins);
  const Eigen::Matrix3d stress = micro::contact_stress(forces, 1.0);  // the direction needs no volume
  return {{"contacts", normals.size()},
          {"fabric_major_direction_deg", out->major_direction_deg},
          {"fabric_anisotropy", out->anisotropy},
          {"stress_major_direction_deg", micro::principal_direction_deg(stress, 0, 1)}};
}

double zone_mean(const micro::Slabs& slabs, const std::vector<double>& v, const std::function<bool(double)>& in) {
  double sum = 0, n = 0;
  for (int k = 0; k < slabs.count; ++k)
    if (in(slabs.centre(k)) && !std::isnan(v[static_cast<std::size_t>(k)])) sum += v[static_cast<std::size_t>(k)], n += 1;
  return n > 0 ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

/// The two snapshots to compare: the requested ones, else the last two the run has.
std::pair<double, double> window(const fs::path& run, const MicroOptions& o) {
  if (fs::exists(snapshot_path(run, "strain", o.to, "csv")) && fs::exists(snapshot_path(run, "strain", o.from, "csv"))) return {o.from, o.to};
  std::vector<double> labels;
  if (!fs::is_directory(run / "snapshots"))
    throw InputError((run / "snapshots").string(), 0, "no snapshots directory", "give the run directory of `shearperm shear`");
  for (const auto& e : fs::directory_iterator(run / "snapshots")) {
    const std::string name = e.path().filename().string();
    if (name.rfind("strain_", 0) == 0 && e.path().extension() == ".csv") labels.push_back(std::stod(name.substr(7, name.size() - 11)));
  }
  std::sort(labels.begin(), labels.end());
  if (labels.size() < 2) throw InputError(run.string(), 0, "fewer than two snapshots", "shear to at least two snapshot strains");
  return {labels[labels.size() - 2], labels.back()};
}

}  // namespace

nlohmann::json analyse_shear_run(const fs::path& run, const MicroOptions& o) {
  const auto [from, to] = window(run, o);
  const Snapshot a = read_snapshot(run, from), b = read_snapshot(run, to), initial = read_snapshot(run, 0.0);
  const double d50 = b.d50, lx = b.box.length(0), area = lx * b.box.length(2);
  micro::Slabs slabs{b.bottom, b.top, std::max(1, static_cast<int>(std::lround((b.top - b.bottom) / (o.slab > 0 ? o.slab : d50))))};
  // free grains: displacement along x (minimum image: far less than a period in one interval) and rotation about z
  std::vector<double> y, dx, dtheta;
  const auto& platen = b.platen;
  double best_rotation = -1;
  std::size_t best = 0;
  for (std::size_t g = 0; g < b.grains.rows(); ++g) {
    if (platen[g] != 0) continue;
    const Eigen::Vector3d &xa = a.position[g], &xb = b.position[g];
    double d = xb[0] - xa[0];
    d -= lx * std::nearbyint(d / lx);
    y.push_back(0.5 * (xa[1] + xb[1])), dx.push_back(d), dtheta.push_back(b.rotation_z[g] - a.rotation_z[g]);
  }
  const std::vector<double> mean_dx = micro::slab_mean(slabs, y, dx), rotation = micro::slab_mean(slabs, y, dtheta);
  const std::vector<double> strain = micro::strain_increment(slabs, mean_dx);
  const micro::Band band = micro::locate_band(slabs, rotation, strain, b.strain - a.strain);
  // the grain that has rotated most (cumulative |θ_z|) inside the band sets the cells' x and z (the paper's Sect. 3.2)
  for (std::size_t g = 0; g < b.grains.rows(); ++g) {
    const double yg = b.position[g][1], rot = std::abs(b.rotation_z[g]);
    if (platen[g] == 0 && yg >= band.lower && yg <= band.upper && rot > best_rotation) best_rotation = rot, best = g;
  }
  const Eigen::Vector3d hub = b.position[best];
  const double cell = o.cell > 0 ? o.cell : 4 * d50;
  std::vector<micro::Sphere> spheres;
  for (std::size_t g = 0; g < b.grains.rows(); ++g) spheres.push_back({b.position[g], b.radius[g]});
  const std::vector<double> porosity = micro::slab_porosity(spheres, 1, slabs.lo, slabs.hi, slabs.count, area, b.box);
  const Contacts cb = contacts_of(b);
  const std::vector<Eigen::Matrix3d> stress = micro::slab_stress(slabs, cb.forces, area);
  const double margin = 2 * d50;
  const auto in_band = [&](double yc) { return yc >= band.lower && yc <= band.upper; };
  const auto in_host = [&](double yc) {
    return (yc < band.lower - margin || yc > band.upper + margin) && yc > slabs.lo + margin && yc < slabs.hi - margin;
  };
  const double band_porosity = zone_mean(slabs, porosity, in_band), host_porosity = zone_mean(slabs, porosity, in_host);

  // profiles.csv (the paper's Fig. 8)
  write_file_atomic(run / "profiles.csv", [&](std::ostream& os) {
    os << fmt::format("# strain_from: {}\n# strain_to: {}\n# reference_stress: {}\n", a.strain, b.strain, b.stress);
    os << "y,porosity,void_ratio,strain_increment,rotation_increment,horizontal_stress,horizontal_stress_ratio,vertical_stress_eq3\n";
    for (int k = 0; k < slabs.count; ++k) {
      const auto i = static_cast<std::size_t>(k);
      const double h = 0.5 * (stress[i](0, 0) + stress[i](2, 2));
      os << fmt::format("{:.9e},{:.6f},{:.6f},{:.6e},{:.6e},{:.6e},{:.6f},{:.6e}\n", slabs.centre(k), porosity[i], porosity[i] / (1 - porosity[i]), strain[i],
                        rotation[i], h, h / b.stress, stress[i](1, 1));
    }
  });
  // fabric.csv (Fig. 9): initial, band and host roses at the later snapshot
  micro::PlaneFabric f0, fb, fh;
  const Contacts c0 = contacts_of(initial);
  const nlohmann::json initial_fabric = zone_fabric(c0, initial.bottom, initial.top, true, initial.bottom, initial.top, o.bins, &f0);
  const nlohmann::json band_fabric = zone_fabric(cb, band.lower, band.upper, true, slabs.lo + margin, slabs.hi - margin, o.bins, &fb);
  const nlohmann::json host_fabric = zone_fabric(cb, band.lower - margin, band.upper + margin, false, slabs.lo + margin, slabs.hi - margin, o.bins, &fh);
  write_file_atomic(run / "fabric.csv", [&](std::ostream& os) {
    os << fmt::format("# strain: {}\n", b.strain) << "angle_lo_deg,angle_hi_deg,initial,band,host\n";
    for (int k = 0; k < o.bins; ++k) {
      const auto i = static_cast<std::size_t>(k);
      os << fmt::format("{:.3f},{:.3f},{:.6f},{:.6f},{:.6f}\n", 180.0 * k / o.bins, 180.0 * (k + 1) / o.bins, f0.rose[i], fb.rose[i], fh.rose[i]);
    }
  });
  nlohmann::json cells = nlohmann::json::array();
  std::string cell_error;
  try {
    for (const micro::UnitCell& c : micro::paper_unit_cells(band, hub[0], hub[2], cell, b.bottom, b.top))
      cells.push_back({{"zone", c.zone}, {"centre", {c.centre[0], c.centre[1], c.centre[2]}}, {"size", c.size}});
  } catch (const std::invalid_argument& e) {
    cell_error = e.what();
  }
  nlohmann::json out = {{"strain_from", a.strain},
                        {"strain_to", b.strain},
                        {"centre", band.centre},
                        {"lower", band.lower},
                        {"upper", band.upper},
                        {"thickness", band.thickness},
                        {"thickness_d50", band.thickness / d50},
                        {"half_maximum_width", band.half_maximum_width},
                        {"peak_strain_increment", band.peak_strain_increment},
                        {"mean_strain_increment", b.strain - a.strain},
                        {"centre_height_fraction", (band.centre - b.bottom) / (b.top - b.bottom)},
                        {"max_rotation_grain", {{"id", best}, {"position", {hub[0], hub[1], hub[2]}}, {"rotation_z", b.rotation_z[best]}}},
                        {"porosity_band", band_porosity},
                        {"porosity_host", host_porosity},
                        {"porosity_difference", band_porosity - host_porosity},
                        {"fabric", {{"initial", initial_fabric}, {"band", band_fabric}, {"host", host_fabric}}},
                        {"unit_cells", cells},
                        {"platen_faces", {b.bottom, b.top}},
                        {"paper", {{"thickness_d50", {13, 16}}, {"centre_height_fraction", 0.75}, {"porosity_band", 0.4}, {"porosity_host", 0.342}}}};
  if (!cell_error.empty()) out["unit_cells_error"] = cell_error;
  write_file_atomic(run / "band.json", [&](std::ostream& os) { os << out.dump(1) << "\n"; });
  return out;
}

Subcommand add_micro(CLI::App& root, const GlobalOptions&) {
  auto run = std::make_shared<std::string>();
  auto opt = std::make_shared<MicroOptions>();
  CLI::App* cmd = root.add_subcommand("micro", "profiles, fabric and shear band of a shear run (profiles.csv, fabric.csv, band.json)");
  cmd->add_option("run", *run, "run directory RUN/ of `shearperm shear`")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--from", opt->from, "strain of the first snapshot of the increment")->capture_default_str();
  cmd->add_option("--to", opt->to, "strain of the second snapshot (profiles, fabric and band at this one)")->capture_default_str();
  cmd->add_option("--slab", opt->slab, "slab thickness of the profiles, m (0: D50)")->capture_default_str();
  cmd->add_option("--cell", opt->cell, "edge of the unit cells, m (0: 4 D50, the paper's 4 mm)")->capture_default_str();
  cmd->add_option("--bins", opt->bins, "rose diagram bins over 180 degrees")->capture_default_str()->check(CLI::PositiveNumber);
  return {cmd, [run, opt] { emit_json(analyse_shear_run(*run, *opt), ""); }};
}

}  // namespace shearperm::app
