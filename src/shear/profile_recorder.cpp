#include "shear/profile_recorder.hpp"

#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "micro/profiles.hpp"

namespace shearperm::shear {

std::string profile_header() { return "step,time,strain,platen_sigma_yy,wave_speed,slab,y,sigma_yy,sigma_xy,velocity_y,kinetic_y\n"; }

std::string profile_rows(const dem::SimpleShear& shear, int slabs) {
  if (slabs < 1) throw std::invalid_argument("profile_rows: slabs must be >= 1");
  const dem::World& w = shear.world();
  const dem::Particles& p = w.particles();
  const micro::Slabs bins{shear.bottom_face(), shear.top_face(), slabs};
  std::vector<micro::SlabContact> contacts;
  for (const dem::World::Contact& c : w.contacts()) {
    const std::size_t i = w.index_of(static_cast<std::size_t>(c.i)), j = w.index_of(static_cast<std::size_t>(c.j));
    const double share = p.radius[i] / (p.radius[i] + p.radius[j]);  // the contact point along the branch
    contacts.push_back({{c.branch, c.force_on_j}, p.position[i][1] + share * c.branch[1]});
  }
  const std::vector<Eigen::Matrix3d> stress = micro::slab_stress(bins, contacts, shear.area());
  std::vector<double> momentum(static_cast<std::size_t>(slabs), 0.0), mass(momentum), kinetic(momentum);
  for (std::size_t g = 0; g < p.size(); ++g) {
    if (shear.platen_of(w.original_index(g)) != dem::Platen::none) continue;
    const int k = bins.of(p.position[g][1]);
    if (k < 0) continue;
    const double vy = p.velocity[g][1];
    momentum[k] += p.mass[g] * vy, mass[k] += p.mass[g], kinetic[k] += 0.5 * p.mass[g] * vy * vy;
  }
  const double slab_volume = bins.width() * shear.area();
  std::string out;
  for (int k = 0; k < slabs; ++k) {
    const auto s = static_cast<std::size_t>(k);
    // compression positive, σ_xy with history.csv's sign (Eq. 3, core/contact_stress.hpp)
    out += fmt::format("{},{:.9e},{:.9e},{:.6e},{:.5e},{},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e}\n", w.steps(), w.time(), shear.strain(),
                       shear.platen_normal_stress(), shear.wave_speed(), k, bins.centre(k), stress[s](1, 1), stress[s](0, 1),
                       mass[s] > 0 ? momentum[s] / mass[s] : 0.0, kinetic[s] / slab_volume);
  }
  return out;
}

}  // namespace shearperm::shear
