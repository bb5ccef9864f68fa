#pragma once
// The DEM system and its time loop: spheres in structure-of-arrays, rigid planes, a periodic box,
// Verlet pair list, the contact law of contact_law.hpp, leap-frog central differences for
// translation and rotation (the paper's Eqs. 1-2), energy bookkeeping and contact records.
//
// Time levels: positions, forces and `time()` at t_n; the stored velocities at t_n - dt/2 (leap-frog);
// `synchronized_velocity` gives v(t_n) = v(t_n - dt/2) + (dt/2) F_n/m for output and energies.
// Same particles, settings and thread count: the same history, bit for bit (per-thread force
// buffers summed in thread order).
#include <cstdint>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include <type_traits>
#include <utility>

#include <omp.h>

#include "dem/contact_law.hpp"
#include "dem/material.hpp"
#include "core/neighbor_pairs.hpp"
#include "core/periodic_box.hpp"
#include "dem/vec.hpp"

namespace shearperm::dem {

using shearperm::PairIndex;
using shearperm::PeriodicBox;

enum class Motion : std::uint8_t { free, fixed, driven };

struct Particles {
  std::vector<Vec3> position, velocity, angular_velocity;  // velocities: see the time levels above
  std::vector<Vec3> force, torque;                          // at t_n
  std::vector<Vec3> rotation;                               // ∫ω dt, rad (for rotation profiles)
  std::vector<double> radius, mass, inertia;
  std::vector<int> material;
  std::vector<Motion> motion;
  std::vector<Vec3> driven_velocity, driven_angular_velocity;  // used when motion == driven
  std::vector<int> body;                                       // rigid body index, or -1

  std::size_t size() const { return radius.size(); }
  /// Appends a sphere of `density`; motion free, at rest, in no body.
  void add(const Vec3& x, double r, int material_index, double density);
};

/// A group of particles moving as one translating rigid body (the platens of a shear test). Along
/// an axis with `driven[a]` its velocity is prescribed; along the others it obeys the summed contact
/// force plus `external_force` over its total mass.
struct RigidBody {
  std::vector<int> members;
  Vec3 velocity = Vec3::Zero();  // at t_n - dt/2, or the prescribed value along driven axes
  std::array<bool, 3> driven{true, true, true};
  Vec3 external_force = Vec3::Zero();
  Vec3 contact_force = Vec3::Zero();  // Σ over members at t_n (output)
  double mass = 0;
};

struct Plane {
  int material = 0;
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3(0, 0, 1);  // unit; the side particles stay on
};

enum class DampingMass { reduced, lighter };

/// The Verlet skin when Settings::skin is 0, as a fraction of the smallest radius.
constexpr double kDefaultSkin = 0.2;

struct Settings {
  double dt = 0;            // s; 0: safety × the Rayleigh critical step
  double safety = 0.2;      // fraction of the Rayleigh step when dt is automatic
  double skin = 0;          // Verlet skin, m; 0: kDefaultSkin × the smallest radius (speed only: no result depends on it)
  double mass_damping = 0;  // C^m / m of Eq. 1, 1/s (paper: 0)
  Vec3 gravity = Vec3::Zero();
  TangentialModel tangential = TangentialModel::thornton_randall;
  DampingOptions damping;
  DampingMass damping_mass = DampingMass::reduced;
  bool record_contacts = true;  // keep per-pair first time, duration, maxima (summary.json)
};

struct Energy {
  double kinetic = 0, elastic = 0;                           // J at t_n (translation + rotation)
  double friction = 0, viscous = 0, mass_damping = 0;         // J dissipated since the start (mass_damping: mass damping and numerical relaxation)
  double external_work = 0;                                   // J done on the system by drivers and gravity
  double initial = 0;                                         // kinetic + elastic at the start
  /// kinetic + elastic + dissipated - external work - initial: zero up to the time-stepping error.
  double balance() const { return kinetic + elastic + friction + viscous + mass_damping - external_work - initial; }
};

struct ContactRecord {
  int i = 0, j = 0;  // j < 0: plane -1 - j
  double first_time = -1, duration = 0, max_overlap = 0, max_normal_force = 0;
};

/// The Rayleigh-wave critical step of the smallest sphere (Thornton & Randall 1988; Li et al. 2005):
/// π R √(ρ/G) / (0.1631 ν + 0.8766), minimum over the particles' materials.
double rayleigh_step(const Particles& p, const std::vector<Material>& materials);

/// Σ term(i) for i < n, over OpenMP threads when `parallel`, the threads' partial sums added in
/// thread order: the same bits for the same thread count. `T` may be a fixed-size Eigen vector, to
/// take several sums in one pass (each component in the same order as alone).
template <class T = double, class Term>
T ordered_sum(std::size_t n, bool parallel, const Term& term) {
  const auto zero = [] { if constexpr (std::is_arithmetic_v<T>) return T{0}; else return T(T::Zero()); };
  const int threads = parallel ? omp_get_max_threads() : 1;
  std::vector<T> part(static_cast<std::size_t>(threads), zero());
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
    T sum = zero();
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) sum += term(i);
    part[static_cast<std::size_t>(omp_get_thread_num())] = sum;
  }
  T total = zero();
  for (const T& v : part) total += v;
  return total;
}

class World {
 public:
  /// Throws std::invalid_argument for r <= 0, non-positive density or moduli, overlapping initial
  /// definitions that cannot be a contact (centres closer than half the smaller radius), a periodic
  /// box too small for its particles, or dt above the critical step.
  World(Particles particles, std::vector<Material> materials, std::vector<Plane> planes, PeriodicBox box, Settings settings,
        std::vector<RigidBody> bodies = {});

  void step();

  /// Strains the periodic cell at `rate` (1/s per axis, < 0 shrinks) from the next step on: each step
  /// the cell and every position are scaled about box.lo by 1 + rate·dt (an affine map; the grains'
  /// velocities stay the fluctuations about it). The work this does on the contacts is added to
  /// the external work of the energy balance. Throws std::invalid_argument for a non-periodic axis.
  void set_box_strain_rate(const Vec3& rate);
  double time() const { return time_; }
  long steps() const { return steps_; }
  double dt() const { return dt_; }
  /// Changes the time step from the next step on (the compaction's FIRE relaxation adapts it and
  /// gives the original back). Throws std::invalid_argument for dt <= 0.
  void set_dt(double dt);
  double critical_step() const { return critical_; }
  /// The particles in the World's own order: above kSpatialSortMin particles they are sorted by
  /// position at construction; original_index / index_of map to and from the order given.
  const Particles& particles() const { return p_; }
  std::size_t original_index(std::size_t i) const { return static_cast<std::size_t>(original_[i]); }
  std::size_t index_of(std::size_t original) const;
  static constexpr std::size_t kSpatialSortMin = 1024;
  Particles& particles() { return p_; }
  std::vector<RigidBody>& bodies() { return bodies_; }
  const std::vector<RigidBody>& bodies() const { return bodies_; }
  const PeriodicBox& box() const { return box_; }
  Vec3 synchronized_velocity(std::size_t i) const;
  Vec3 synchronized_angular_velocity(std::size_t i) const;
  /// Grain i's kinetic energy at t_n (translation + rotation, synchronized velocities; 0 if fixed):
  /// the term energy() sums.
  double kinetic_energy(std::size_t i) const;
  Energy energy() const;
  /// Books `joules` taken out of (or, if negative, put into) the grains' motion by a scheme outside
  /// the integrator (the compaction's FIRE relaxation sets velocities), with the numerical damping.
  void add_numerical_dissipation(double joules) { energy_.mass_damping += joules; }
  /// Every pair that has touched since the start, in the original numbering, sorted by (i, j), plane
  /// contacts (j < 0) after a particle's pairs.
  std::vector<ContactRecord> contact_records() const;
  /// Contacts touching now (pair list order, then planes).
  std::size_t touching() const;

  /// One touching grain-grain contact now: the pair (original numbering), the branch vector from
  /// the centre of i to the (minimum) image of j, and the force on j (normal + tangential).
  struct Contact {
    int i = 0, j = 0;
    Vec3 branch = Vec3::Zero();
    Vec3 force_on_j = Vec3::Zero();
    double normal_force = 0;  // along the branch, compressive > 0
    bool sliding = false;
  };
  /// The touching grain-grain contacts (plane contacts are not included), for Eq. 3 and snapshots.
  std::vector<Contact> contacts() const;
  /// The same into `out` (cleared first; its capacity is kept, for callers that ask every few steps).
  void contacts(std::vector<Contact>& out) const;
  /// Σ over the touching grain pairs of (elastic force on j) ⊙ (branch i → j) at the last force
  /// evaluation, J: divided by the cell volume, the diagonal of Eq. 3's stress without the dashpots
  /// (compression positive). The cell's strain ε_a changes the elastic energy by -virial_a dε_a.
  Vec3 elastic_virial() const { return affine_virial_; }

  /// The whole dynamic state (particles, bodies, pair list with contact histories, records, energy
  /// accumulators, time), so that load() then step() continues bit for bit. Settings, materials
  /// and planes are not saved: they come from the scene, which the caller must match.
  void save(std::ostream& os) const;
  /// Throws std::runtime_error for a truncated stream or one saved with another particle count.
  void load(std::istream& is);

  /// Throws std::runtime_error naming the cause when the run has gone unstable: a non-finite value,
  /// or an energy balance error above 25% of the energy put in (a time step beyond stability).
  void check_stability() const;

 private:
  void rebuild_pairs();
  /// The first listed pair whose i is `particle` or above (the list is sorted by i).
  std::size_t first_pair_from(std::size_t particle) const;
  /// Part `part` of `parts` of the pair list: the pairs whose i lies in the part's share of the
  /// particles. The force loop gives one part to each thread, affine_virial() walks them in order.
  std::pair<std::size_t, std::size_t> pair_range(int part, int parts) const;
  /// Sets split_ (at construction): which first particles each thread's part of the pairs holds.
  void plan_thread_split();
  /// Removes the pairs of two grains of one rigid body (they do not interact).
  void drop_same_body(std::vector<PairIndex>& pairs) const;
  bool same_body(std::size_t i, std::size_t j) const { return p_.body[i] >= 0 && p_.body[i] == p_.body[j]; }
  void sort_spatially();
  void deform_box();
  /// Threads only pay off beyond a few thousand grains (fork and join cost more than a small step).
  bool parallel_worthwhile() const { return p_.size() >= 2048; }
  void compute_forces(double ds_dt);
  /// Σ over touching grain pairs of (elastic force on j) ⊙ (branch i → j), recomputed from the
  /// state (after load(); compute_forces keeps affine_virial_ up to date).
  Vec3 affine_virial() const;
  /// Throws std::runtime_error when a loaded state's indices or list lengths do not fit together.
  void check_loaded_indices() const;
  void integrate();
  double energy_scale() const;

  Particles p_;
  std::vector<Material> materials_;
  std::vector<Plane> planes_;
  PeriodicBox box_;
  Settings s_;
  std::vector<RigidBody> bodies_;
  std::vector<PairParameters> mixed_;                     // [material * materials + material]
  const PairParameters& pair_parameters(std::size_t i, std::size_t j) const {
    return mixed_[static_cast<std::size_t>(p_.material[i]) * materials_.size() + static_cast<std::size_t>(p_.material[j])];
  }
  std::vector<std::vector<PairParameters>> plane_mixed_;  // [plane][material]
  double dt_ = 0, critical_ = 0, skin_ = 0, r_max_ = 0, time_ = 0;
  long steps_ = 0;
  std::vector<PairIndex> pairs_;
  std::vector<ContactState> pair_state_;
  std::vector<ContactState> plane_state_;  // [plane * N + particle]
  // parallel to pair_state_ / plane_state_, empty when unused (Mindlin law; records off)
  std::vector<ThorntonRandallState> pair_tr_, plane_tr_;
  std::vector<ContactHistory> pair_history_, plane_history_;
  bool use_tr() const { return s_.tangential == TangentialModel::thornton_randall; }
  std::vector<std::size_t> split_;  // thread t's pairs have first particles in [split_[t], split_[t+1])
  int split_threads_ = 0;
  std::vector<Vec3> built_at_;                 // positions at the last list build, moved with the cell
  Vec3 built_stretch_ = Vec3::Ones();          // the cell's stretch per axis since that build
  std::map<std::pair<int, int>, ContactRecord> finished_;  // records of pairs that left the list
  Energy energy_;
  Vec3 box_rate_ = Vec3::Zero();
  Vec3 affine_virial_ = Vec3::Zero();  // of the last force evaluation; deform_box's work
  std::vector<std::vector<Vec3>> force_buffer_, torque_buffer_;  // per thread (compute_forces)
  std::vector<std::int32_t> original_;         // original index of each particle
  mutable std::vector<std::int32_t> inverse_;  // and back (built on first use)
};

}  // namespace shearperm::dem
