// World: construction (checks, the spatial sort, the first force evaluation and the leap-frog
// start), the time step as a list of named steps, and the queries on energies and contacts. The
// steps' work lives in their own files (world.hpp names them).
#include "dem/world.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

namespace shearperm::dem {
namespace {

std::string at_particle(std::size_t i) { return "particle " + std::to_string(i) + ": "; }

}  // namespace

World::World(Particles particles, std::vector<Material> materials, std::vector<Plane> planes, PeriodicBox box, Settings settings,
             std::vector<RigidBody> bodies)
    : p_(std::move(particles)), materials_(std::move(materials)), planes_(std::move(planes)), box_(box), s_(settings), bodies_(std::move(bodies)) {
  const std::size_t n = p_.size();
  for (const Material& m : materials_)
    if (!(m.shear_modulus > 0 && m.density > 0 && m.poisson > -1 && m.poisson < 0.5 && m.friction >= 0 && m.damping >= 0))
      throw std::invalid_argument("material '" + m.name + "': needs shear modulus > 0, density > 0, -1 < poisson < 0.5, friction and damping >= 0");
  double r_min = 1e300, r_max = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(p_.radius[i] > 0)) throw std::invalid_argument(at_particle(i) + "radius must be positive");
    if (p_.material[i] < 0 || static_cast<std::size_t>(p_.material[i]) >= materials_.size())
      throw std::invalid_argument(at_particle(i) + "unknown material");
    r_min = std::min(r_min, p_.radius[i]), r_max = std::max(r_max, p_.radius[i]);
    p_.position[i] = box_.wrap(p_.position[i]);
  }
  for (Plane& pl : planes_) {
    if (!(pl.normal.norm() > 0)) throw std::invalid_argument("plane normal must be non-zero");
    pl.normal.normalize();
  }
  forces_ = ForceLoop(materials_, planes_, n, use_tr(), s_.record_contacts);

  critical_ = n > 0 ? rayleigh_step(p_, materials_) : 1.0;
  if (s_.dt > critical_)
    throw std::invalid_argument("dt = " + std::to_string(s_.dt) + " s is above the critical (Rayleigh) step " + std::to_string(critical_) +
                                " s; lower it or leave it out for the automatic step");
  if (!(s_.safety > 0 && s_.safety <= 1)) throw std::invalid_argument("safety must be in (0, 1]");
  dt_ = s_.dt > 0 ? s_.dt : s_.safety * critical_;
  const double skin = s_.skin > 0 ? s_.skin : kDefaultSkin * (n > 0 ? r_min : 1.0);
  if (n > 0) box_.check_range(2 * r_max + skin);
  neighbours_ = NeighbourList(skin, r_max, use_tr(), s_.record_contacts);
  for (RigidBody& b : bodies_)
    for (int m : b.members)
      if (m < 0 || static_cast<std::size_t>(m) >= n) throw std::invalid_argument("rigid body member " + std::to_string(m) + " is not a particle");
  original_ = sort_spatially(p_, bodies_, box_);
  for (RigidBody& b : bodies_) {
    b.mass = 0;
    for (int m : b.members) b.mass += p_.mass.at(static_cast<std::size_t>(m)), p_.body[static_cast<std::size_t>(m)] = static_cast<int>(&b - bodies_.data());
    for (int m : b.members) p_.velocity[static_cast<std::size_t>(m)] = b.velocity, p_.angular_velocity[static_cast<std::size_t>(m)] = Vec3::Zero();
  }

  split_.plan(p_, box_, r_max, parallel());
  neighbours_.rebuild(p_, box_);
  for (const PairIndex& pr : neighbours_.pairs) {
    const double d = box_.minimum_image(p_.position[pr.j] - p_.position[pr.i]).norm();  // (one body's grains are not listed)
    if (d < 0.5 * std::min(p_.radius[pr.i], p_.radius[pr.j]))
      throw std::invalid_argument("particles " + std::to_string(original_[static_cast<std::size_t>(pr.i)]) + " and " +
                                  std::to_string(original_[static_cast<std::size_t>(pr.j)]) +
                                  " overlap by more than half the smaller radius: two definitions of the same grain?");
  }
  compute_forces(0.0);  // F(x0); no tangential increment yet
  leap_frog::start(p_, bodies_, dt_);
  const Energy e0 = energy();
  energy_.initial = e0.kinetic + e0.elastic;
}

std::size_t World::index_of(std::size_t original) const {
  if (inverse_.size() != original_.size()) {
    inverse_.resize(original_.size());
    for (std::size_t k = 0; k < original_.size(); ++k) inverse_[static_cast<std::size_t>(original_[k])] = static_cast<std::int32_t>(k);
  }
  return static_cast<std::size_t>(inverse_.at(original));
}

void World::set_dt(double dt) {
  if (!(dt > 0)) throw std::invalid_argument("the time step must be positive");
  dt_ = dt;
}

void World::set_box_strain_rate(const Vec3& rate) { cell_.set_rate(rate, box_); }

void World::step() {
  integrate();    // leap-frog kick and drift: v(t_n + dt/2), x(t_n + dt)
  deform_cell();  // the cell's affine map, and its work on the contacts
  time_ += dt_;
  ++steps_;
  if (neighbours_.needs_rebuild(p_.position, box_, parallel())) neighbours_.rebuild(p_, box_);
  compute_forces(dt_);  // force clear, contacts, thread sum: F(t_n + dt)
}

void World::integrate() { leap_frog::kick_and_drift(p_, bodies_, box_, s_.gravity, s_.mass_damping, dt_, parallel(), energy_); }

void World::compute_forces(double ds_dt) {
  forces_.clear(p_);
  forces_.add_contacts(p_, neighbours_, split_, planes_, box_, s_, time_, dt_, ds_dt, parallel());
  forces_.sum_threads(p_, s_.gravity, energy_, parallel());
}

void World::deform_cell() {
  if (!cell_.deforming()) return;
  const Vec3 factor = cell_.step_factor(dt_);
  energy_.external_work += DeformingCell::work(forces_.affine_virial(), factor);  // at t_n's elastic forces
  DeformingCell::apply(factor, box_, p_.position, neighbours_.built_at, parallel());
  neighbours_.stretched(factor);
}

Vec3 World::synchronized_velocity(std::size_t i) const { return leap_frog::synchronized_velocity(p_, i, dt_); }

Vec3 World::synchronized_angular_velocity(std::size_t i) const { return leap_frog::synchronized_angular_velocity(p_, i, dt_); }

double World::kinetic_energy(std::size_t i) const { return leap_frog::kinetic_energy(p_, i, dt_); }

Energy World::energy() const {
  Energy e = energy_;
  e.kinetic = ordered_sum(p_.size(), parallel(), [this](std::size_t i) { return kinetic_energy(i); });
  return e;
}

double World::energy_scale() const {
  const Energy e = energy();
  return std::max({std::abs(e.initial) + std::abs(e.external_work), e.friction + e.viscous + e.mass_damping, 1e-300});
}

void World::check_stability() const {
  const Energy e = energy();
  if (!std::isfinite(e.kinetic) || !std::isfinite(e.elastic))
    throw std::runtime_error("the DEM run diverged (non-finite energy) at step " + std::to_string(steps_) + "; lower dt or safety");
  if (std::abs(e.balance()) > 0.25 * energy_scale())
    throw std::runtime_error("energy balance broken at step " + std::to_string(steps_) + " (error " + std::to_string(e.balance()) +
                             " J against " + std::to_string(energy_scale()) + " J put in): the time step is beyond stability; lower dt or safety");
}

std::vector<ContactRecord> World::contact_records() const {
  ContactRecords all = neighbours_.finished;
  if (!s_.record_contacts) return {};
  const NeighbourList& list = neighbours_;
  for (std::size_t k = 0; k < list.pairs.size(); ++k) fold_history(all, list.pairs[k].i, list.pairs[k].j, list.history[k]);
  const std::size_t n = p_.size();
  for (std::size_t k = 0; k < planes_.size(); ++k)
    for (std::size_t i = 0; i < n; ++i) fold_history(all, static_cast<int>(i), -1 - static_cast<int>(k), forces_.plane_history[k * n + i]);
  std::vector<ContactRecord> out;
  for (auto [key, r] : all) {  // back to the caller's particle numbering, i < j
    r.i = original_[static_cast<std::size_t>(r.i)];
    if (r.j >= 0) r.j = original_[static_cast<std::size_t>(r.j)];
    if (r.j >= 0 && r.j < r.i) std::swap(r.i, r.j);
    out.push_back(r);
  }
  std::sort(out.begin(), out.end(), [](const ContactRecord& a, const ContactRecord& b) {
    return a.i != b.i ? a.i < b.i : (a.j >= 0) != (b.j >= 0) ? a.j >= 0 : a.j >= 0 ? a.j < b.j : a.j > b.j;
  });
  return out;
}

std::vector<World::Contact> World::contacts() const {
  std::vector<Contact> out;
  contacts(out);
  return out;
}

void World::contacts(std::vector<Contact>& out) const {
  out.clear();
  const NeighbourList& list = neighbours_;
  const auto contact = [&](std::size_t k) {
    const ContactState& st = list.state[k];
    const auto i = static_cast<std::size_t>(list.pairs[k].i), j = static_cast<std::size_t>(list.pairs[k].j);
    Contact c;
    c.i = original_[i], c.j = original_[j];
    c.branch = box_.minimum_image(p_.position[j] - p_.position[i]);
    const Vec3 n = c.branch.normalized();
    // the stored tangential force is on i; the normal force pushes j along +n
    c.force_on_j = st.normal_force * n - st.tangential_force;
    c.normal_force = st.normal_force;
    c.sliding = st.sliding;
    return c;
  };
  // over threads, each a contiguous share of the list, joined in list order: the same list
  const int threads = parallel() ? omp_get_max_threads() : 1;
  std::vector<std::vector<Contact>> part(static_cast<std::size_t>(threads));
  const std::size_t listed = list.pairs.size();
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num()), parts = static_cast<std::size_t>(omp_get_num_threads());
    std::vector<Contact>& mine = t == 0 ? out : part[t];
    for (std::size_t k = listed * t / parts; k < listed * (t + 1) / parts; ++k)
      if (list.state[k].touching) mine.push_back(contact(k));
  }
  for (int t = 1; t < threads; ++t) out.insert(out.end(), part[static_cast<std::size_t>(t)].begin(), part[static_cast<std::size_t>(t)].end());
}

std::size_t World::touching() const {
  std::size_t c = 0;
  for (const ContactState& st : neighbours_.state) c += st.touching;
  for (const ContactState& st : forces_.plane_state) c += st.touching;
  return c;
}

}  // namespace shearperm::dem
