#pragma once
// The DEM system and its time loop (LAMMPS's Verlet::run, YADE's engine list): the bodies
// (particles.hpp), a periodic box that may deform (deforming_cell.hpp), the Verlet pair list with
// its skin and the contact states it carries (neighbour_list.hpp, grains sorted in space first:
// spatial_sort.hpp), the force loop (force_loop.hpp) over the contact law of contact_law.hpp,
// shared between OpenMP threads as thread_split.hpp says, the leap-frog integrator for translation
// and rotation (leap_frog.hpp, the paper's Eqs. 1-2), energy bookkeeping and contact records.
//
// Time levels: positions, forces and `time()` at t_n; the stored velocities at t_n - dt/2 (leap-frog);
// `synchronized_velocity` gives v(t_n) = v(t_n - dt/2) + (dt/2) F_n/m for output and energies.
// Same particles, settings and thread count: the same history, bit for bit (per-thread force
// buffers summed in thread order).
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "core/neighbor_pairs.hpp"
#include "core/periodic_box.hpp"
#include "dem/contact_law.hpp"
#include "dem/contact_records.hpp"
#include "dem/deforming_cell.hpp"
#include "dem/energy.hpp"
#include "dem/force_loop.hpp"
#include "dem/leap_frog.hpp"
#include "dem/material.hpp"
#include "dem/neighbour_list.hpp"
#include "dem/particles.hpp"
#include "dem/settings.hpp"
#include "dem/spatial_sort.hpp"
#include "dem/thread_split.hpp"
#include "dem/vec.hpp"

namespace shearperm::dem {

using shearperm::PairIndex;
using shearperm::PeriodicBox;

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
  static constexpr std::size_t kSpatialSortMin = dem::kSpatialSortMin;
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
  Vec3 elastic_virial() const { return forces_.affine_virial(); }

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
  /// The three phases of a force evaluation at t_n (force clear, contacts, thread sum); `ds_dt`:
  /// see ForceLoop::add_contacts.
  void compute_forces(double ds_dt);
  void integrate();
  /// Strains the cell by one step of cell_'s rate (nothing when it is zero), with its work.
  void deform_cell();
  bool parallel() const { return parallel_worthwhile(p_.size()); }
  bool use_tr() const { return s_.tangential == TangentialModel::thornton_randall; }
  /// Throws std::runtime_error when a loaded state's indices or list lengths do not fit together.
  void check_loaded_indices() const;
  double energy_scale() const;

  Particles p_;
  std::vector<Material> materials_;
  std::vector<Plane> planes_;
  PeriodicBox box_;
  Settings s_;
  std::vector<RigidBody> bodies_;
  double dt_ = 0, critical_ = 0, time_ = 0;
  long steps_ = 0;
  NeighbourList neighbours_;  // the pair list and its contacts' states
  ThreadSplit split_;         // the threads' shares of the pairs
  ForceLoop forces_;          // pair parameters, plane contacts, thread buffers, affine virial
  DeformingCell cell_;        // the periodic cell's strain rate
  Energy energy_;
  std::vector<std::int32_t> original_;         // original index of each particle
  mutable std::vector<std::int32_t> inverse_;  // and back (built on first use)
};

}  // namespace shearperm::dem
