#pragma once
// The force loop of a World (YADE's InteractionLoop; LAMMPS's pair granular compute and fix
// wall/gran): over the listed pairs and the planes, the contact geometry (contact_geometry.hpp),
// the pair's parameters (material.hpp's mix, YADE's Ip2) and the contact law (contact_law.hpp,
// YADE's Law2) give each touching contact's force and torque. Also held here: the mixed pair
// parameters, the plane contacts' state (one per plane and particle, no list), the per-thread
// force buffers and the affine virial the deforming cell's work needs. Nothing here throws.
//
// Threads (thread_split.hpp): each takes the pairs of its ThreadSplit range into its own force
// and torque buffers (thread 0 into the particles' arrays); the buffers and the per-thread energy
// sums are added in thread order, so the same thread count gives the same bits.
#include <cstddef>
#include <vector>

#include "core/periodic_box.hpp"
#include "dem/contact_lanes.hpp"
#include "dem/contact_law.hpp"
#include "dem/energy.hpp"
#include "dem/material.hpp"
#include "dem/neighbour_list.hpp"
#include "dem/particles.hpp"
#include "dem/settings.hpp"
#include "dem/thread_split.hpp"
#include "dem/vec.hpp"

namespace shearperm::dem {

class ForceLoop {
 public:
  ForceLoop() = default;
  /// The pair parameters of every two of `materials` and of each plane with each material, and an
  /// untouched contact per plane and particle (with a Thornton-Randall memory / a contact record
  /// when `thornton_randall` / `record_contacts`). The materials must be valid (World checks).
  ForceLoop(const std::vector<Material>& materials, const std::vector<Plane>& planes, std::size_t particles, bool thornton_randall,
            bool record_contacts);

  // The plane contacts' state, [plane * N + particle] (tr and history empty when unused); World's
  // checkpoint writes and reads them.
  std::vector<ContactState> plane_state;
  std::vector<ThorntonRandallState> plane_tr;
  std::vector<ContactHistory> plane_history;

  /// Force clear: the per-thread buffers (zero already, cleared by the sum that last read them) and
  /// zero per-thread energy sums, for omp_get_max_threads() threads. The particles' forces and
  /// torques, which thread 0 adds into, are zeroed by add_contacts.
  void clear(Particles& p);
  /// Zeroes the particles' forces and torques, then adds every touching contact's force and torque
  /// at t_n (positions at t_n, velocities at t_n - dt/2) into them (thread 0) and the thread
  /// buffers, steps the contacts' states, records and per-thread sums.
  /// `ds_dt`: the tangential displacement is the relative velocity × ds_dt (0 at the very first
  /// evaluation); `time`, `dt`: for the contact records. Over threads when `parallel`.
  void add_contacts(Particles& p, NeighbourList& list, const ThreadSplit& split, const std::vector<Plane>& planes,
                    const shearperm::PeriodicBox& box, const Settings& s, double time, double dt, double ds_dt, bool parallel);
  /// Sums the threads' buffers (in thread order) and gravity into the particles' force and torque,
  /// and the threads' energy sums into `energy` (friction and viscous work added, elastic energy
  /// set) and the affine virial.
  void sum_threads(Particles& p, const Vec3& gravity, Energy& energy, bool parallel);

  /// Σ over touching grain pairs of (elastic force on j) ⊙ (branch i → j) of the last evaluation.
  const Vec3& affine_virial() const { return affine_virial_; }
  /// The same recomputed from the state, in the force loop's order (after a checkpoint's load).
  void recompute_affine_virial(const Particles& p, const NeighbourList& list, const ThreadSplit& split, const shearperm::PeriodicBox& box,
                               bool parallel);

 private:
  const PairParameters& pair_parameters(const Particles& p, std::size_t i, std::size_t j) const {
    return mixed_[static_cast<std::size_t>(p.material[i]) * materials_ + static_cast<std::size_t>(p.material[j])];
  }

  std::size_t materials_ = 0;
  std::vector<PairParameters> mixed_;                     // [material * materials + material]
  std::vector<std::vector<PairParameters>> plane_mixed_;  // [plane][material]
  int threads_ = 1;                                       // of the current evaluation (clear)
  std::vector<std::vector<Vec3>> force_buffer_, torque_buffer_;  // per thread, empty for thread 0 (it adds into the particles')
  std::vector<double> friction_, viscous_, elastic_;             // per thread, this evaluation
  std::vector<Vec3> virial_;                                     // per thread, this evaluation
  std::vector<TouchingPairs> touching_;                          // per thread, the vector kernel's scratch
  Vec3 affine_virial_ = Vec3::Zero();                            // of the last evaluation
};

}  // namespace shearperm::dem
