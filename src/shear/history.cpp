#include "shear/history.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "micro/sample_stress.hpp"
#include "micro/slab_porosity.hpp"
#include "micro/stress.hpp"

namespace shearperm::shear {
namespace {

bool free_grain(const dem::SimpleShear& s, int original) { return s.platen_of(static_cast<std::size_t>(original)) == dem::Platen::none; }

}  // namespace

ShearMeasures measure(const dem::SimpleShear& s) {
  const dem::World& w = s.world();
  ShearMeasures m;
  std::vector<micro::SampleContact> contacts;
  std::size_t free_ends = 0, sliding = 0;
  const dem::Particles& grains = w.particles();
  for (const dem::World::Contact& c : w.contacts()) {
    const double ri = grains.radius[w.index_of(static_cast<std::size_t>(c.i))], rj = grains.radius[w.index_of(static_cast<std::size_t>(c.j))];
    const bool free_i = free_grain(s, c.i), free_j = free_grain(s, c.j);
    contacts.push_back({c.branch, c.force_on_j, ri, rj, free_i, free_j});
    free_ends += static_cast<std::size_t>(free_i) + static_cast<std::size_t>(free_j);
    sliding += c.sliding;
  }
  m.contacts = contacts.size();
  m.stress = micro::sample_stress(contacts, s.area() * s.height());
  m.mean_stress = micro::mean_stress(m.stress);
  m.stress_ratio = micro::stress_ratio(m.stress);
  m.sliding_fraction = contacts.empty() ? 0.0 : static_cast<double>(sliding) / static_cast<double>(contacts.size());
  m.coordination = s.free_grains() > 0 ? static_cast<double>(free_ends) / static_cast<double>(s.free_grains()) : 0.0;
  std::vector<micro::Sphere> spheres;
  for (std::size_t i = 0; i < grains.size(); ++i) spheres.push_back({grains.position[i], grains.radius[i]});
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
  m.stress_ratio = micro::stress_ratio(m.stress);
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

}  // namespace shearperm::shear
