#include "micro/band_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <ostream>

#include <fmt/format.h>

#include "core/paper.hpp"
#include "micro/shear_band.hpp"
#include "micro/slab_porosity.hpp"
#include "micro/stress.hpp"

namespace shearperm::micro {
namespace {

struct Contacts {
  std::vector<SlabContact> forces;
  std::vector<Eigen::Vector3d> normals;
};

/// The snapshot's contacts with the contact point's height (i's centre plus r_i/(r_i + r_j) of the branch).
Contacts contacts_of(const ShearState& s) {
  Contacts out;
  const auto& r = s.radius;
  for (const ShearState::Contact& c : s.contacts) {
    out.forces.push_back({{c.branch, c.force}, s.position[c.i][1] + c.branch[1] * r[c.i] / (r[c.i] + r[c.j])});
    out.normals.push_back(c.branch.normalized());
  }
  return out;
}

/// The fabric and the Eq. 3 stress of the contacts whose point lies inside (or outside) [lo, hi].
nlohmann::json zone_fabric(const Contacts& c, double lo, double hi, bool inside, double lo_all, double hi_all, int bins, PlaneFabric* out) {
  std::vector<Eigen::Vector3d> normals;
  std::vector<ContactForce> forces;
  for (std::size_t k = 0; k < c.forces.size(); ++k) {
    const double y = c.forces[k].midpoint;
    if (y < lo_all || y > hi_all || ((y >= lo && y <= hi) != inside)) continue;
    normals.push_back(c.normals[k]), forces.push_back(c.forces[k].contact);
  }
  *out = plane_fabric(normals, 0, 1, bins);
  const Eigen::Matrix3d stress = contact_stress(forces, 1.0);  // the direction needs no volume
  return {{"contacts", normals.size()},
          {"fabric_major_direction_deg", out->major_direction_deg},
          {"fabric_anisotropy", out->anisotropy},
          {"stress_major_direction_deg", principal_direction_deg(stress, 0, 1)}};
}

double zone_mean(const Slabs& slabs, const std::vector<double>& v, const std::function<bool(double)>& in) {
  double sum = 0, n = 0;
  for (int k = 0; k < slabs.count; ++k)
    if (in(slabs.centre(k)) && !std::isnan(v[static_cast<std::size_t>(k)])) sum += v[static_cast<std::size_t>(k)], n += 1;
  return n > 0 ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

/// The grain that has rotated most (cumulative |θ_z|) inside the band: it sets the cells' x and z
/// (the paper's Sect. 3.2).
std::size_t most_rotated(const ShearState& b, const Band& band) {
  double best_rotation = -1;
  std::size_t best = 0;
  for (std::size_t g = 0; g < b.position.size(); ++g) {
    const double yg = b.position[g][1], rot = std::abs(b.rotation_z[g]);
    if (b.platen[g] == 0 && yg >= band.lower && yg <= band.upper && rot > best_rotation) best_rotation = rot, best = g;
  }
  return best;
}

/// Slab profiles of the free grains' x displacement (minimum image: far less than a period in one
/// interval) and rotation about z from a to b; fills r's increments.
void increments(const ShearState& a, const ShearState& b, BandAnalysis& r) {
  const double lx = b.box.length(0);
  std::vector<double> y, dx, dtheta;
  for (std::size_t g = 0; g < b.position.size(); ++g) {
    if (b.platen[g] != 0) continue;
    const Eigen::Vector3d &xa = a.position[g], &xb = b.position[g];
    double d = xb[0] - xa[0];
    d -= lx * std::nearbyint(d / lx);
    y.push_back(0.5 * (xa[1] + xb[1])), dx.push_back(d), dtheta.push_back(b.rotation_z[g] - a.rotation_z[g]);
  }
  const std::vector<double> mean_dx = slab_mean(r.slabs, y, dx);
  r.rotation_increment = slab_mean(r.slabs, y, dtheta);
  r.strain_increment = strain_increment(r.slabs, mean_dx);
}

nlohmann::json paper_band() {
  // whole D50s, as band.json has always written them
  const int low = static_cast<int>(paper::value("band_thickness_d50_low")), high = static_cast<int>(paper::value("band_thickness_d50_high"));
  return {{"thickness_d50", {low, high}},
          {"centre_height_fraction", paper::value("band_centre_height_fraction")},
          {"porosity_band", paper::value("porosity_band")},
          {"porosity_host", paper::value("porosity_host")}};
}

}  // namespace

BandAnalysis analyse_band(const ShearState& initial, const ShearState& a, const ShearState& b, const BandOptions& o) {
  BandAnalysis r;
  const double d50 = b.d50, area = b.box.length(0) * b.box.length(2);
  r.slabs = Slabs{b.bottom, b.top, std::max(1, static_cast<int>(std::lround((b.top - b.bottom) / (o.slab > 0 ? o.slab : d50))))};
  r.strain_from = a.strain, r.strain_to = b.strain, r.reference_stress = b.stress;
  increments(a, b, r);
  const Slabs& slabs = r.slabs;
  const Band band = locate_band(slabs, r.rotation_increment, r.strain_increment, b.strain - a.strain);
  const std::size_t best = most_rotated(b, band);
  const Eigen::Vector3d hub = b.position[best];
  const double cell = o.cell > 0 ? o.cell : 4 * d50;
  std::vector<Sphere> spheres;
  for (std::size_t g = 0; g < b.position.size(); ++g) spheres.push_back({b.position[g], b.radius[g]});
  r.porosity = slab_porosity(spheres, 1, slabs.lo, slabs.hi, slabs.count, area, b.box);
  const Contacts cb = contacts_of(b);
  r.stress = slab_stress(slabs, cb.forces, area);
  const double margin = 2 * d50;
  const auto in_band = [&](double yc) { return yc >= band.lower && yc <= band.upper; };
  const auto in_host = [&](double yc) {
    return (yc < band.lower - margin || yc > band.upper + margin) && yc > slabs.lo + margin && yc < slabs.hi - margin;
  };
  const double band_porosity = zone_mean(slabs, r.porosity, in_band), host_porosity = zone_mean(slabs, r.porosity, in_host);
  const Contacts c0 = contacts_of(initial);
  const nlohmann::json initial_fabric = zone_fabric(c0, initial.bottom, initial.top, true, initial.bottom, initial.top, o.bins, &r.initial);
  const nlohmann::json band_fabric = zone_fabric(cb, band.lower, band.upper, true, slabs.lo + margin, slabs.hi - margin, o.bins, &r.band);
  const nlohmann::json host_fabric = zone_fabric(cb, band.lower - margin, band.upper + margin, false, slabs.lo + margin, slabs.hi - margin, o.bins, &r.host);
  nlohmann::json cells = nlohmann::json::array();
  std::string cell_error;
  try {
    for (const UnitCell& c : paper_unit_cells(band, hub[0], hub[2], cell, b.bottom, b.top))
      cells.push_back({{"zone", c.zone}, {"centre", {c.centre[0], c.centre[1], c.centre[2]}}, {"size", c.size}});
  } catch (const std::invalid_argument& e) {
    cell_error = e.what();
  }
  r.summary = {{"strain_from", a.strain},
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
               {"paper", paper_band()}};
  if (!cell_error.empty()) r.summary["unit_cells_error"] = cell_error;
  return r;
}

void write_profiles(std::ostream& os, const BandAnalysis& r) {
  os << fmt::format("# strain_from: {}\n# strain_to: {}\n# reference_stress: {}\n", r.strain_from, r.strain_to, r.reference_stress);
  os << "y,porosity,void_ratio,strain_increment,rotation_increment,horizontal_stress,horizontal_stress_ratio,vertical_stress_eq3\n";
  for (int k = 0; k < r.slabs.count; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const double h = 0.5 * (r.stress[i](0, 0) + r.stress[i](2, 2));
    os << fmt::format("{:.9e},{:.6f},{:.6f},{:.6e},{:.6e},{:.6e},{:.6f},{:.6e}\n", r.slabs.centre(k), r.porosity[i], r.porosity[i] / (1 - r.porosity[i]),
                      r.strain_increment[i], r.rotation_increment[i], h, h / r.reference_stress, r.stress[i](1, 1));
  }
}

void write_fabric(std::ostream& os, const BandAnalysis& r, int bins) {
  os << fmt::format("# strain: {}\n", r.strain_to) << "angle_lo_deg,angle_hi_deg,initial,band,host\n";
  for (int k = 0; k < bins; ++k) {
    const auto i = static_cast<std::size_t>(k);
    os << fmt::format("{:.3f},{:.3f},{:.6f},{:.6f},{:.6f}\n", 180.0 * k / bins, 180.0 * (k + 1) / bins, r.initial.rose[i], r.band.rose[i], r.host.rose[i]);
  }
}

}  // namespace shearperm::micro
