#include "dem/world.hpp"

#include "dem/hertz_normal.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace shearperm::dem {
namespace {

std::string at_particle(std::size_t i) { return "particle " + std::to_string(i) + ": "; }

double reduced(double a, double b) { return a * b / (a + b); }


}  // namespace

void Particles::add(const Vec3& x, double r, int material_index, double density) {
  position.push_back(x);
  velocity.push_back(Vec3::Zero());
  angular_velocity.push_back(Vec3::Zero());
  force.push_back(Vec3::Zero());
  torque.push_back(Vec3::Zero());
  rotation.push_back(Vec3::Zero());
  radius.push_back(r);
  const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  mass.push_back(m);
  inertia.push_back(0.4 * m * r * r);
  material.push_back(material_index);
  motion.push_back(Motion::free);
  driven_velocity.push_back(Vec3::Zero());
  driven_angular_velocity.push_back(Vec3::Zero());
  body.push_back(-1);
}

double rayleigh_step(const Particles& p, const std::vector<Material>& materials) {
  double step = 1e300;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Material& m = materials.at(static_cast<std::size_t>(p.material[i]));
    step = std::min(step, std::numbers::pi * p.radius[i] * std::sqrt(m.density / m.shear_modulus) / (0.1631 * m.poisson + 0.8766));
  }
  return step;
}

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
  mixed_.resize(materials_.size() * materials_.size());
  for (std::size_t a = 0; a < materials_.size(); ++a)
    for (std::size_t b = 0; b < materials_.size(); ++b) mixed_[a * materials_.size() + b] = mix(materials_[a], materials_[b]);
  plane_mixed_.assign(planes_.size(), std::vector<PairParameters>(materials_.size()));
  for (std::size_t k = 0; k < planes_.size(); ++k)
    for (std::size_t b = 0; b < materials_.size(); ++b) plane_mixed_[k][b] = mix(materials_.at(static_cast<std::size_t>(planes_[k].material)), materials_[b]);

  critical_ = n > 0 ? rayleigh_step(p_, materials_) : 1.0;
  if (s_.dt > critical_)
    throw std::invalid_argument("dt = " + std::to_string(s_.dt) + " s is above the critical (Rayleigh) step " + std::to_string(critical_) +
                                " s; lower it or leave it out for the automatic step");
  if (!(s_.safety > 0 && s_.safety <= 1)) throw std::invalid_argument("safety must be in (0, 1]");
  dt_ = s_.dt > 0 ? s_.dt : s_.safety * critical_;
  skin_ = s_.skin > 0 ? s_.skin : kDefaultSkin * (n > 0 ? r_min : 1.0);
  r_max_ = r_max;
  if (n > 0) box_.check_range(2 * r_max + skin_);
  for (RigidBody& b : bodies_)
    for (int m : b.members)
      if (m < 0 || static_cast<std::size_t>(m) >= n) throw std::invalid_argument("rigid body member " + std::to_string(m) + " is not a particle");
  sort_spatially();
  for (RigidBody& b : bodies_) {
    b.mass = 0;
    for (int m : b.members) b.mass += p_.mass.at(static_cast<std::size_t>(m)), p_.body[static_cast<std::size_t>(m)] = static_cast<int>(&b - bodies_.data());
    for (int m : b.members) p_.velocity[static_cast<std::size_t>(m)] = b.velocity, p_.angular_velocity[static_cast<std::size_t>(m)] = Vec3::Zero();
  }

  plan_thread_split();
  rebuild_pairs();
  for (const PairIndex& pr : pairs_) {
    const double d = box_.minimum_image(p_.position[pr.j] - p_.position[pr.i]).norm();  // (one body's grains are not listed)
    if (d < 0.5 * std::min(p_.radius[pr.i], p_.radius[pr.j]))
      throw std::invalid_argument("particles " + std::to_string(original_[static_cast<std::size_t>(pr.i)]) + " and " +
                                  std::to_string(original_[static_cast<std::size_t>(pr.j)]) +
                                  " overlap by more than half the smaller radius: two definitions of the same grain?");
  }
  plane_state_.assign(planes_.size() * n, ContactState{});
  if (use_tr()) plane_tr_.assign(planes_.size() * n, ThorntonRandallState{});
  if (s_.record_contacts) plane_history_.assign(planes_.size() * n, ContactHistory{});
  compute_forces(0.0);  // F(x0); no tangential increment yet
  // leap-frog start: v(-dt/2) = v(0) - (dt/2) F(0)/m (bodies: along their free axes)
  for (RigidBody& b : bodies_) {
    Vec3 f = b.external_force;
    for (int m : b.members) f += p_.force[static_cast<std::size_t>(m)];
    for (int a = 0; a < 3; ++a)
      if (!b.driven[a]) b.velocity[a] -= 0.5 * dt_ * f[a] / b.mass;
  }
  for (std::size_t i = 0; i < n; ++i)
    if (p_.motion[i] == Motion::free && p_.body[i] < 0) {
      p_.velocity[i] -= 0.5 * dt_ * p_.force[i] / p_.mass[i];
      p_.angular_velocity[i] -= 0.5 * dt_ * p_.torque[i] / p_.inertia[i];
    }
  const Energy e0 = energy();
  energy_.initial = e0.kinetic + e0.elastic;
}

namespace {

/// Adds one stretch of a pair's contact history (nothing if it never touched) to its record.
void fold_history(std::map<std::pair<int, int>, ContactRecord>& records, int i, int j, const ContactHistory& h) {
  if (h.first_time < 0) return;
  ContactRecord& r = records[{i, j}];
  r.i = i, r.j = j;
  r.first_time = r.first_time < 0 ? h.first_time : std::min(r.first_time, h.first_time);
  r.duration += h.duration;
  r.max_overlap = std::max(r.max_overlap, h.max_overlap);
  r.max_normal_force = std::max(r.max_normal_force, h.max_normal_force);
}

/// The spatial sort's axes, slowest first: z, y, x, unless z is periodic and another axis is not
/// (the shear's y, between the platens); that axis then comes first. No pairs cross its faces, so
/// equal shares of the pairs cost alike on every thread (with z slowest, the first thread's pairs
/// across the periodic z face reached the far end of the arrays).
std::array<int, 3> sort_axes(const PeriodicBox& box) {
  if (box.periodic[2] && !box.periodic[1]) return {1, 2, 0};
  if (box.periodic[2] && !box.periodic[0]) return {0, 2, 1};
  return {2, 1, 0};
}

/// Applies `order` (new position k holds old element order[k]) to one array.
template <class T>
void permute(std::vector<T>& v, const std::vector<std::size_t>& order) {
  std::vector<T> out;
  out.reserve(v.size());
  for (std::size_t k : order) out.push_back(v[k]);
  v.swap(out);
}

}  // namespace

void World::sort_spatially() {
  const std::size_t n = p_.size();
  original_.resize(n);
  for (std::size_t i = 0; i < n; ++i) original_[i] = static_cast<std::int32_t>(i);
  if (n < kSpatialSortMin) return;
  // cells of the interaction range, slowest axis first (sort_axes): neighbours in space become neighbours in memory,
  // so the force loop finds particle j in the cache (LIGGGHTS and LAMMPS sort atoms the same way)
  // (the cell is that of the default skin, 0.2 r_min, whatever the skin: the skin is a speed knob
  // that leaves the results' bits alone, and the grains' order would change them)
  double r_max = 0, r_min = 1e300;
  for (double r : p_.radius) r_max = std::max(r_max, r), r_min = std::min(r_min, r);
  Vec3 lo = p_.position[0];
  for (const Vec3& x : p_.position) lo = lo.cwiseMin(x);
  const double cell = 2 * r_max + kDefaultSkin * r_min;
  const std::array<int, 3> axis = sort_axes(box_);
  std::vector<std::uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 c = (p_.position[i] - lo) / cell;
    const auto slow = static_cast<std::uint64_t>(c[axis[0]]), middle = static_cast<std::uint64_t>(c[axis[1]]), fast = static_cast<std::uint64_t>(c[axis[2]]);
    key[i] = (slow << 42) | (middle << 21) | fast;
  }
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&key](std::size_t a, std::size_t b) { return key[a] < key[b]; });
  permute(p_.position, order), permute(p_.velocity, order), permute(p_.angular_velocity, order), permute(p_.force, order);
  permute(p_.torque, order), permute(p_.rotation, order), permute(p_.radius, order), permute(p_.mass, order);
  permute(p_.inertia, order), permute(p_.material, order), permute(p_.motion, order), permute(p_.driven_velocity, order);
  permute(p_.driven_angular_velocity, order), permute(p_.body, order);
  std::vector<std::int32_t> internal(n);
  for (std::size_t k = 0; k < n; ++k) original_[k] = static_cast<std::int32_t>(order[k]), internal[order[k]] = static_cast<std::int32_t>(k);
  for (RigidBody& b : bodies_)
    for (int& m : b.members) m = internal[static_cast<std::size_t>(m)];
}

std::size_t World::index_of(std::size_t original) const {
  if (inverse_.size() != original_.size()) {
    inverse_.resize(original_.size());
    for (std::size_t k = 0; k < original_.size(); ++k) inverse_[static_cast<std::size_t>(original_[k])] = static_cast<std::int32_t>(k);
  }
  return static_cast<std::size_t>(inverse_.at(original));
}

void World::rebuild_pairs() {
  std::vector<PairIndex> fresh = build_pairs(p_.position, p_.radius, box_, skin_);
  // two grains of one rigid body do not interact: they are not listed
  drop_same_body(fresh);
  std::vector<ContactState> states(fresh.size());
  std::vector<ThorntonRandallState> tr(use_tr() ? fresh.size() : 0);
  std::vector<ContactHistory> history(s_.record_contacts ? fresh.size() : 0);
  // carry the history of pairs still listed (both lists sorted); file the records of the others
  const auto file_record = [this](std::size_t a) {
    if (s_.record_contacts) fold_history(finished_, pairs_[a].i, pairs_[a].j, pair_history_[a]);
  };
  std::size_t a = 0;
  for (std::size_t b = 0; b < fresh.size(); ++b) {
    while (a < pairs_.size() && pairs_[a] < fresh[b]) file_record(a++);
    if (a < pairs_.size() && pairs_[a] == fresh[b]) {
      states[b] = pair_state_[a];
      if (!tr.empty()) tr[b] = pair_tr_[a];
      if (!history.empty()) history[b] = pair_history_[a];
      ++a;
    }
  }
  for (; a < pairs_.size(); ++a) file_record(a);
  pairs_ = std::move(fresh);
  pair_state_ = std::move(states);
  pair_tr_ = std::move(tr);
  pair_history_ = std::move(history);
  built_at_ = p_.position;
  built_stretch_ = Vec3::Ones();
}

std::size_t World::first_pair_from(std::size_t particle) const {
  const auto at = std::lower_bound(pairs_.begin(), pairs_.end(), particle,
                                   [](const PairIndex& pr, std::size_t i) { return static_cast<std::size_t>(pr.i) < i; });
  return static_cast<std::size_t>(at - pairs_.begin());
}

void World::drop_same_body(std::vector<PairIndex>& pairs) const {
  std::erase_if(pairs, [this](const PairIndex& pr) { return same_body(static_cast<std::size_t>(pr.i), static_cast<std::size_t>(pr.j)); });
}

void World::plan_thread_split() {
  // the threads' shares of the first particles, set once from the grains as given (a resumed run
  // builds the same World first, so it gets the same split): equal shares of the pairs within a
  // widened reach (a skin of 2 r_max, whatever the list's: the split must not depend on the skin),
  // which counts the neighbours of a gas too. Equal shares of the particles would not do: the
  // pairs across the periodic face of the sort's slowest axis (where it is periodic) all belong to the first particles
  // (on the default scene's 8 mm depth the first of two threads was ~16% slower)
  split_threads_ = parallel_worthwhile() ? omp_get_max_threads() : 1;
  split_.assign(static_cast<std::size_t>(split_threads_) + 1, p_.size());
  split_[0] = 0;
  std::vector<PairIndex> near = build_pairs(p_.position, p_.radius, box_, 2 * r_max_);
  drop_same_body(near);
  for (int t = 1; t < split_threads_ && !near.empty(); ++t)
    split_[static_cast<std::size_t>(t)] = static_cast<std::size_t>(near[near.size() * static_cast<std::size_t>(t) / static_cast<std::size_t>(split_threads_)].i);
}

std::pair<std::size_t, std::size_t> World::pair_range(int part, int parts) const {
  const std::size_t n = p_.size();
  // the planned split, or, for another thread count than planned, equal shares of the particles
  const auto from = [&](int k) {
    if (k >= parts) return pairs_.size();
    return first_pair_from(parts == split_threads_ ? split_[static_cast<std::size_t>(k)] : n * static_cast<std::size_t>(k) / static_cast<std::size_t>(parts));
  };
  return {from(part), from(part + 1)};
}

namespace {

/// Keeps the record of a touching contact up to date.
void record(ContactHistory& h, double overlap, double normal_force, double time, double dt) {
  if (h.first_time < 0) h.first_time = time;
  h.duration += dt;
  h.max_overlap = std::max(h.max_overlap, overlap);
  h.max_normal_force = std::max(h.max_normal_force, normal_force);
}

/// One contact's share of the cell's affine virial: the elastic force on j (Hertz along the normal,
/// minus the stored tangential force, which acts on i) times the branch, component by component.
/// The dashpots are left out: they act on the grains' own (non-affine) motion.
Vec3 affine_term(const Vec3& branch, const Vec3& normal, double hertz_force, const ContactState& st) {
  return (hertz_force * normal - st.tangential_force).cwiseProduct(branch);
}

void release(ContactState& st, ThorntonRandallState* tr) {
  st = ContactState{};
  if (tr) *tr = ThorntonRandallState{};
}

}  // namespace


void World::compute_forces(double ds_dt) {
  const std::size_t n = p_.size();
  const int threads = omp_get_max_threads();
  // per-thread force and torque buffers, summed in thread order: deterministic for a thread count
  if (force_buffer_.size() != static_cast<std::size_t>(threads)) {
    force_buffer_.assign(static_cast<std::size_t>(threads), std::vector<Vec3>(n, Vec3::Zero()));
    torque_buffer_.assign(static_cast<std::size_t>(threads), std::vector<Vec3>(n, Vec3::Zero()));
  }
  auto& f = force_buffer_;
  auto& t = torque_buffer_;
  const bool direct = threads == 1;  // one thread accumulates straight into the particles' arrays
  if (direct) {
    std::fill(p_.force.begin(), p_.force.end(), Vec3::Zero());
    std::fill(p_.torque.begin(), p_.torque.end(), Vec3::Zero());
  }  // the threads' buffers are zero: allocated so, and cleared by the sum that reads them (below)
  std::vector<double> friction(static_cast<std::size_t>(threads), 0.0), viscous(static_cast<std::size_t>(threads), 0.0),
      elastic(static_cast<std::size_t>(threads), 0.0);
  std::vector<Vec3> virial(static_cast<std::size_t>(threads), Vec3::Zero());
  const bool reduced_damping_mass = s_.damping_mass == DampingMass::reduced;
  const double time_now = time_;
  // record the contact time as one dt per step in contact (the first force evaluation only starts it)
  const double record_dt = ds_dt > 0 ? dt_ : 0.0;
#pragma omp parallel if (parallel_worthwhile())
  {
    const auto tid = static_cast<std::size_t>(omp_get_thread_num());
    std::vector<Vec3>& fo = direct ? p_.force : f[tid];
    std::vector<Vec3>& to = direct ? p_.torque : t[tid];
    double friction_sum = 0, viscous_sum = 0, elastic_sum = 0;  // thread-local: no false sharing
    Vec3 virial_sum = Vec3::Zero();
    // each thread takes the pairs of a contiguous range of first particles (pair_range): which pairs
    // a thread sums, and in which order, does not depend on the listed pairs that do not touch, so
    // the skin and the rebuild schedule leave the results' bits alone
    const auto [first, last] = pair_range(omp_get_thread_num(), omp_get_num_threads());
    for (std::size_t k = first; k < last; ++k) {
      const PairIndex pr = pairs_[k];
      ContactState& st = pair_state_[static_cast<std::size_t>(k)];
      ThorntonRandallState* tr = pair_tr_.empty() ? nullptr : &pair_tr_[static_cast<std::size_t>(k)];
      const auto i = static_cast<std::size_t>(pr.i), j = static_cast<std::size_t>(pr.j);
      const Vec3 d = box_.minimum_image_wrapped(p_.position[j] - p_.position[i]);
      const double reach = p_.radius[i] + p_.radius[j];
      if (d.squaredNorm() >= reach * reach) {  // most listed pairs are only near: no square root
        if (st.touching) release(st, tr);
        continue;
      }
      const ContactGeometry g = sphere_sphere(p_.position[i], p_.radius[i], p_.position[i] + d, p_.radius[j]);
      ContactInputs in{g,
                       relative_velocity(p_.velocity[i], p_.angular_velocity[i], g.arm_i, p_.velocity[j], p_.angular_velocity[j], g.arm_j),
                       2 * reduced(p_.radius[i], p_.radius[j]),
                       reduced_damping_mass ? reduced(p_.mass[i], p_.mass[j]) : std::min(p_.mass[i], p_.mass[j]),
                       pair_parameters(i, j),
                       ds_dt,
                       s_.tangential,
                       s_.damping};
      const ContactForce cf = contact_force(in, st, tr);
      st.touching = true;
      if (s_.record_contacts) record(pair_history_[static_cast<std::size_t>(k)], g.overlap, st.normal_force, time_now, record_dt);
      fo[i] += cf.on_i, fo[j] -= cf.on_i;
      to[i] += g.arm_i.cross(cf.on_i), to[j] -= g.arm_j.cross(cf.on_i);
      friction_sum += cf.friction_work, viscous_sum += cf.viscous_work, elastic_sum += cf.elastic_energy;
      virial_sum += affine_term(d, g.normal, cf.hertz_force, st);
    }
    // planes: each particle's own entries, no write conflicts
#pragma omp for schedule(static)
    for (std::int64_t ii = 0; ii < static_cast<std::int64_t>(n); ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      for (std::size_t k = 0; k < planes_.size(); ++k) {
        ContactState& st = plane_state_[k * n + i];
        ThorntonRandallState* tr = plane_tr_.empty() ? nullptr : &plane_tr_[k * n + i];
        const ContactGeometry g = sphere_plane(p_.position[i], p_.radius[i], planes_[k].point, planes_[k].normal);
        if (g.overlap <= 0) {
          if (st.touching) release(st, tr);
          continue;
        }
        ContactInputs in{g,
                         relative_velocity(p_.velocity[i], p_.angular_velocity[i], g.arm_i, Vec3::Zero(), Vec3::Zero(), Vec3::Zero()),
                         2 * p_.radius[i],
                         p_.mass[i],
                         plane_mixed_[k][static_cast<std::size_t>(p_.material[i])],
                         ds_dt,
                         s_.tangential,
                         s_.damping};
        const ContactForce cf = contact_force(in, st, tr);
        st.touching = true;
        if (s_.record_contacts) record(plane_history_[k * n + i], g.overlap, st.normal_force, time_now, record_dt);
        fo[i] += cf.on_i;
        to[i] += g.arm_i.cross(cf.on_i);
        friction_sum += cf.friction_work, viscous_sum += cf.viscous_work, elastic_sum += cf.elastic_energy;
      }
    }
    friction[tid] = friction_sum, viscous[tid] = viscous_sum, elastic[tid] = elastic_sum, virial[tid] = virial_sum;
  }
  double el = 0;
#pragma omp parallel for schedule(static) if (parallel_worthwhile())
  for (std::size_t i = 0; i < n; ++i) {  // per particle, threads' buffers in thread order
    if (direct) {
      p_.force[i] += p_.mass[i] * s_.gravity;
      continue;
    }
    Vec3 fs = p_.mass[i] * s_.gravity, ts = Vec3::Zero();
    for (int th = 0; th < threads; ++th) {  // every buffer, also of threads the runtime may not start
      Vec3& fb = f[static_cast<std::size_t>(th)][i];
      Vec3& tb = t[static_cast<std::size_t>(th)][i];
      fs += fb, ts += tb;
      fb = Vec3::Zero(), tb = Vec3::Zero();  // ready for the next evaluation, in this parallel pass
    }
    p_.force[i] = fs, p_.torque[i] = ts;
  }
  for (int th = 0; th < threads; ++th)
    energy_.friction += friction[static_cast<std::size_t>(th)], energy_.viscous += viscous[static_cast<std::size_t>(th)], el += elastic[static_cast<std::size_t>(th)];
  energy_.elastic = el;
  affine_virial_ = Vec3::Zero();
  for (const Vec3& v : virial) affine_virial_ += v;
}

Vec3 World::affine_virial() const {
  // the pair loop's sum, in its order and over its threads' split (pair_range), here one after the other
  const int parts = parallel_worthwhile() ? omp_get_max_threads() : 1;
  Vec3 total = Vec3::Zero();
  for (int part = 0; part < parts; ++part) {
    Vec3 sum = Vec3::Zero();
    const auto [first, last] = pair_range(part, parts);
    for (std::size_t k = first; k < last; ++k) {
      const ContactState& st = pair_state_[k];
      if (!st.touching) continue;
      const auto i = static_cast<std::size_t>(pairs_[k].i), j = static_cast<std::size_t>(pairs_[k].j);
      const Vec3 d = box_.minimum_image_wrapped(p_.position[j] - p_.position[i]);
      const ContactGeometry g = sphere_sphere(p_.position[i], p_.radius[i], p_.position[i] + d, p_.radius[j]);
      const double root = std::sqrt(2 * reduced(p_.radius[i], p_.radius[j]) * g.overlap);
      const HertzNormal h = hertz_normal(g.overlap, 2 * reduced(p_.radius[i], p_.radius[j]), pair_parameters(i, j).e_star, root);
      sum += affine_term(d, g.normal, h.force, st);
    }
    total += sum;
  }
  return total;
}

void World::integrate() {
  const std::size_t n = p_.size();
  const double damp = 0.5 * s_.mass_damping * dt_;
  double mass_work = 0, external = 0;
  for (RigidBody& b : bodies_) {
    b.contact_force = Vec3::Zero();
    for (int m : b.members) b.contact_force += p_.force[static_cast<std::size_t>(m)];
    for (int a = 0; a < 3; ++a)
      if (!b.driven[a]) b.velocity[a] += dt_ * (b.contact_force[a] + b.external_force[a]) / b.mass;
    // drivers and the external force do work on the system: -(contact force) along driven axes
    for (int a = 0; a < 3; ++a)
      external += dt_ * b.velocity[a] * (b.driven[a] ? -b.contact_force[a] : b.external_force[a]);
  }
  // per-thread partial sums of the work terms, added in thread order (deterministic for a thread count)
  const int threads = omp_get_max_threads();
  std::vector<double> mass_part(static_cast<std::size_t>(threads), 0.0), external_part(static_cast<std::size_t>(threads), 0.0);
#pragma omp parallel if (parallel_worthwhile())
  {
    const auto tid = static_cast<std::size_t>(omp_get_thread_num());
    double mw = 0, ew = 0;
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (p_.body[i] >= 0) {
        p_.velocity[i] = bodies_[static_cast<std::size_t>(p_.body[i])].velocity;
        p_.angular_velocity[i] = Vec3::Zero();
      } else if (p_.motion[i] == Motion::fixed) {
        p_.velocity[i] = Vec3::Zero(), p_.angular_velocity[i] = Vec3::Zero();
      } else if (p_.motion[i] == Motion::driven) {
        p_.velocity[i] = p_.driven_velocity[i], p_.angular_velocity[i] = p_.driven_angular_velocity[i];
        ew -= dt_ * (p_.force[i].dot(p_.velocity[i]) + p_.torque[i].dot(p_.angular_velocity[i]));
        ew += dt_ * (p_.mass[i] * s_.gravity).dot(p_.velocity[i]);
      } else {
        // Eq. 1 by central differences: v+ = [(1 - α dt/2) v- + dt F/m] / (1 + α dt/2), α = C^m/m
        const Vec3 v_old = p_.velocity[i];
        p_.velocity[i] = ((1 - damp) * v_old + dt_ * p_.force[i] / p_.mass[i]) / (1 + damp);
        p_.angular_velocity[i] += dt_ * p_.torque[i] / p_.inertia[i];  // Eq. 2 (sphere: I = 2/5 m r²)
        if (s_.mass_damping != 0) mw += s_.mass_damping * p_.mass[i] * (0.5 * (v_old + p_.velocity[i])).squaredNorm() * dt_;
        ew += dt_ * (p_.mass[i] * s_.gravity).dot(0.5 * (v_old + p_.velocity[i]));
      }
      p_.position[i] = box_.wrap(p_.position[i] + dt_ * p_.velocity[i]);
      p_.rotation[i] += dt_ * p_.angular_velocity[i];
    }
    mass_part[tid] = mw, external_part[tid] = ew;
  }
  for (int th = 0; th < threads; ++th) mass_work += mass_part[static_cast<std::size_t>(th)], external += external_part[static_cast<std::size_t>(th)];
  energy_.mass_damping += mass_work;
  energy_.external_work += external;
}

void World::deform_box() {
  if (box_rate_.isZero()) return;
  const Vec3 factor = Vec3::Ones() + dt_ * box_rate_;
  // the work the moving faces do on the contacts, -Σ F_j·Δl with Δl = (factor - 1) ⊙ l the affine
  // change of each branch, from the elastic forces of the last force evaluation (t_n): the force
  // loop summed F_j ⊙ l (affine_virial_), so no contact is visited again here
  const double work = -affine_virial_.dot(factor - Vec3::Ones());
  energy_.external_work += work;
  // the positions at the last list build move with the cell, so that the rebuild test in step()
  // sees only the grains' own motion; the cell's stretch since then is kept beside them
  const auto n = static_cast<std::int64_t>(p_.size());
#pragma omp parallel for schedule(static) if (parallel_worthwhile())
  for (std::int64_t ii = 0; ii < n; ++ii)
    for (int a = 0; a < 3; ++a) {
      auto& x = p_.position[static_cast<std::size_t>(ii)][a];
      x = box_.lo[a] + (x - box_.lo[a]) * factor[a];
      auto& b = built_at_[static_cast<std::size_t>(ii)][a];
      b = box_.lo[a] + (b - box_.lo[a]) * factor[a];
    }
  built_stretch_ = built_stretch_.cwiseProduct(factor);
  for (int a = 0; a < 3; ++a) box_.hi[a] = box_.lo[a] + box_.length(a) * factor[a];
}

void World::set_dt(double dt) {
  if (!(dt > 0)) throw std::invalid_argument("the time step must be positive");
  dt_ = dt;
}

void World::set_box_strain_rate(const Vec3& rate) {
  for (int a = 0; a < 3; ++a)
    if (rate[a] != 0 && !box_.periodic[a]) throw std::invalid_argument("only periodic axes of the box can be strained");
  box_rate_ = rate;
}

void World::step() {
  integrate();
  deform_box();
  time_ += dt_;
  ++steps_;
  double moved = 0;
  const auto n = static_cast<std::int64_t>(p_.size());
#pragma omp parallel for reduction(max : moved) schedule(static) if (parallel_worthwhile())
  for (std::int64_t i = 0; i < n; ++i)
    moved = std::max(moved, box_.minimum_image_wrapped(p_.position[static_cast<std::size_t>(i)] - built_at_[static_cast<std::size_t>(i)]).squaredNorm());
  // the list holds while no pair can have closed its skin: each grain has moved by at most
  // √moved off its (cell-mapped) position at the build, and the cell's stretch since then,
  // ε = max |F_a - 1|, changes a separation of up to 2 r_max + skin by at most ε (2 r_max + skin)
  const double stretch = (built_stretch_ - Vec3::Ones()).cwiseAbs().maxCoeff();
  if (2 * std::sqrt(moved) + stretch * (2 * r_max_ + skin_) > skin_) rebuild_pairs();
  compute_forces(dt_);
}

Vec3 World::synchronized_velocity(std::size_t i) const {
  if (p_.body[i] >= 0 || p_.motion[i] != Motion::free) return p_.velocity[i];
  return p_.velocity[i] + 0.5 * dt_ * p_.force[i] / p_.mass[i];
}

Vec3 World::synchronized_angular_velocity(std::size_t i) const {
  if (p_.body[i] >= 0 || p_.motion[i] != Motion::free) return p_.angular_velocity[i];
  return p_.angular_velocity[i] + 0.5 * dt_ * p_.torque[i] / p_.inertia[i];
}

double World::kinetic_energy(std::size_t i) const {
  if (p_.motion[i] == Motion::fixed) return 0.0;
  return 0.5 * p_.mass[i] * synchronized_velocity(i).squaredNorm() + 0.5 * p_.inertia[i] * synchronized_angular_velocity(i).squaredNorm();
}

Energy World::energy() const {
  Energy e = energy_;
  e.kinetic = ordered_sum(p_.size(), parallel_worthwhile(), [this](std::size_t i) { return kinetic_energy(i); });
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
  std::map<std::pair<int, int>, ContactRecord> all = finished_;
  if (!s_.record_contacts) return {};
  for (std::size_t k = 0; k < pairs_.size(); ++k) fold_history(all, pairs_[k].i, pairs_[k].j, pair_history_[k]);
  const std::size_t n = p_.size();
  for (std::size_t k = 0; k < planes_.size(); ++k)
    for (std::size_t i = 0; i < n; ++i) fold_history(all, static_cast<int>(i), -1 - static_cast<int>(k), plane_history_[k * n + i]);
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
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const ContactState& st = pair_state_[k];
    if (!st.touching) continue;
    const auto i = static_cast<std::size_t>(pairs_[k].i), j = static_cast<std::size_t>(pairs_[k].j);
    Contact c;
    c.i = original_[i], c.j = original_[j];
    c.branch = box_.minimum_image(p_.position[j] - p_.position[i]);
    const Vec3 n = c.branch.normalized();
    // the stored tangential force is on i; the normal force pushes j along +n
    c.force_on_j = st.normal_force * n - st.tangential_force;
    c.normal_force = st.normal_force;
    c.sliding = st.sliding;
    out.push_back(c);
  }
}

std::size_t World::touching() const {
  std::size_t c = 0;
  for (const ContactState& st : pair_state_) c += st.touching;
  for (const ContactState& st : plane_state_) c += st.touching;
  return c;
}

}  // namespace shearperm::dem
