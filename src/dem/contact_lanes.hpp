#pragma once
// The vector contact kernel: the grain pairs of one thread's part of the pair list through the
// contact law W at a time (contact_law.hpp instantiated for Lanes<W>, lanes.hpp). The touching pairs
// are first gathered into a compact list (their indices and branch vectors, structure of arrays),
// then taken in blocks of W: each block's positions, velocities, radii, masses, pair parameters
// and contact states are loaded lane by lane, the geometry and the law run on the lanes, and the
// forces, torques, states, records and energy sums are written back pair by pair in list order,
// so a thread adds the same terms in the same order as the one-pair loop (force_loop.cpp): only
// the law's own arithmetic differs (contracted multiply-adds, the lanes' cube root).
//
// One kernel per instruction-set level, picked at run time: AVX-512 (x86-64-v4, W = 8), AVX2 with
// FMA (x86-64-v3, W = 4) and SSE2 (any x86-64, W = 2); LaneIsa::automatic takes the best this CPU
// runs. Nothing here throws.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/periodic_box.hpp"
#include "dem/contact_law.hpp"
#include "dem/material.hpp"
#include "dem/neighbour_list.hpp"
#include "dem/particles.hpp"

namespace shearperm::dem {

/// The best level this CPU runs (never `automatic`).
LaneIsa best_lane_isa();
/// `isa`, with `automatic` resolved (best_lane_isa), or the best below it that this CPU runs.
LaneIsa runnable_lane_isa(LaneIsa isa);
/// "sse2", "avx2", "avx512" (and "automatic").
std::string lane_isa_name(LaneIsa isa);

/// The touching pairs of a batch, compacted (structure of arrays): list index and branch i → j,
/// the first `count` entries. Each thread keeps its own between steps (ForceLoop), sized to the
/// listed pairs, so no step allocates.
struct TouchingPairs {
  std::vector<std::uint32_t> pair;
  std::vector<double> dx, dy, dz;
  std::size_t count = 0;
};

/// One thread's grain pairs for the kernel: pairs [first, last) of `list`, forces and torques into
/// `force` / `torque` (the thread's buffers).
struct PairBatch {
  const Particles* particles;
  NeighbourList* list;
  std::size_t first, last;
  const shearperm::PeriodicBox* box;
  const PairParameters* mixed;  // [material * materials + material]
  std::size_t materials;
  TangentialModel tangential;
  DampingOptions damping;
  bool reduced_damping_mass;
  bool record_contacts;
  double time, record_dt, ds_dt;
  std::vector<Vec3>* force;
  std::vector<Vec3>* torque;
  TouchingPairs* touching;  // the thread's scratch
};

/// The thread's sums, added in list order.
struct PairSums {
  double friction = 0, viscous = 0, elastic = 0;
  Vec3 virial = Vec3::Zero();  // Σ (elastic force on j) ⊙ (branch i → j)
};

/// y[k] = ∛x[k] (x ≥ 0) by the lanes' cube_root (lanes.hpp) compiled at level `isa`
/// (runnable_lane_isa applied), for tests and benchmarks.
void cube_root_lanes(LaneIsa isa, const double* x, double* y, std::size_t n);

/// Every listed pair of the batch: releases the pairs that no longer touch, steps the touching ones
/// through the law at level `isa` (runnable_lane_isa applied), adds their forces and torques and
/// the sums.
void add_pair_contacts_lanes(LaneIsa isa, const PairBatch& batch, PairSums& sums);

}  // namespace shearperm::dem
