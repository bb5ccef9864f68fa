#pragma once
// The Verlet pair list of a World (Allen & Tildesley 1987, Sect. 5.3; LAMMPS's Neighbor): every
// pair of grains whose surfaces are closer than the skin, sorted by (i, j), with the contact
// state each listed pair carries from step to step and across rebuilds (LAMMPS keeps it in fix
// neigh/history, YADE in its InteractionContainer). The list is rebuilt when a pair could have
// closed its skin (needs_rebuild). Nothing here throws.
#include <cstddef>
#include <vector>

#include "core/neighbor_pairs.hpp"
#include "core/periodic_box.hpp"
#include "dem/contact_law.hpp"
#include "dem/contact_records.hpp"
#include "dem/particles.hpp"
#include "dem/vec.hpp"

namespace shearperm::dem {

/// build_pairs (core/neighbor_pairs.hpp) without the pairs of two grains of one rigid body: they
/// do not interact, so they are never listed.
std::vector<shearperm::PairIndex> interacting_pairs(const Particles& p, const shearperm::PeriodicBox& box, double skin);

class NeighbourList {
 public:
  NeighbourList() = default;
  /// `r_max`: the largest radius. `thornton_randall` / `record_contacts`: whether the pairs carry
  /// a Thornton-Randall memory / a contact record beside their ContactState.
  NeighbourList(double skin, double r_max, bool thornton_randall, bool record_contacts);

  // The list's contents, parallel arrays by listed pair (tr and history empty when unused); the
  // force loop updates the states, World's checkpoint writes and reads them all.
  std::vector<shearperm::PairIndex> pairs;
  std::vector<ContactState> state;
  std::vector<ThorntonRandallState> tr;
  std::vector<ContactHistory> history;
  ContactRecords finished;     // records of pairs that have left the list (World's numbering)
  std::vector<Vec3> built_at;  // positions at the last build, moved with the cell

  /// Lists the pairs anew. The pairs still listed keep their state; the records of the pairs that
  /// are dropped go to `finished`.
  void rebuild(const Particles& p, const shearperm::PeriodicBox& box);
  /// Whether some pair may have closed its skin since the last build (then the list must be
  /// rebuilt before the next force evaluation). Over OpenMP threads when `parallel`.
  bool needs_rebuild(const std::vector<Vec3>& position, const shearperm::PeriodicBox& box, bool parallel) const;
  /// The cell has stretched by `factor` per axis (built_at was mapped with it by the caller).
  void stretched(const Vec3& factor) { built_stretch_ = built_stretch_.cwiseProduct(factor); }
  /// The cell's stretch per axis since the last build (the rebuild test reads it; a checkpoint
  /// keeps it, as a compaction strains the cell between builds).
  const Vec3& stretch_since_build() const { return built_stretch_; }
  void restore_stretch(const Vec3& stretch) { built_stretch_ = stretch; }

  double skin() const { return skin_; }
  double r_max() const { return r_max_; }

 private:
  double skin_ = 0, r_max_ = 0;
  bool thornton_randall_ = false, record_contacts_ = false;
  Vec3 built_stretch_ = Vec3::Ones();  // the cell's stretch per axis since the last build
};

}  // namespace shearperm::dem
