#include "dem/force_loop.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "dem/contact_geometry.hpp"
#include "dem/contact_lanes.hpp"
#include "dem/contact_records.hpp"
#include "dem/hertz_normal.hpp"

namespace shearperm::dem {

ForceLoop::ForceLoop(const std::vector<Material>& materials, const std::vector<Plane>& planes, std::size_t particles, bool thornton_randall,
                     bool record_contacts)
    : materials_(materials.size()) {
  mixed_.resize(materials.size() * materials.size());
  for (std::size_t a = 0; a < materials.size(); ++a)
    for (std::size_t b = 0; b < materials.size(); ++b) mixed_[a * materials.size() + b] = mix(materials[a], materials[b]);
  plane_mixed_.assign(planes.size(), std::vector<PairParameters>(materials.size()));
  for (std::size_t k = 0; k < planes.size(); ++k)
    for (std::size_t b = 0; b < materials.size(); ++b) plane_mixed_[k][b] = mix(materials.at(static_cast<std::size_t>(planes[k].material)), materials[b]);
  plane_state.assign(planes.size() * particles, ContactState{});
  if (thornton_randall) plane_tr.assign(planes.size() * particles, ThorntonRandallState{});
  if (record_contacts) plane_history.assign(planes.size() * particles, ContactHistory{});
}

void ForceLoop::clear(Particles& p) {
  const std::size_t n = p.size();
  threads_ = omp_get_max_threads();
  const auto threads = static_cast<std::size_t>(threads_);
  // per-thread force and torque buffers, summed in thread order: deterministic for a thread count
  if (force_buffer_.size() != threads) {  // none for thread 0 (it adds into the particles' arrays)
    force_buffer_.assign(threads, {}), torque_buffer_.assign(threads, {});
    for (std::size_t th = 1; th < threads; ++th) force_buffer_[th].assign(n, Vec3::Zero()), torque_buffer_[th].assign(n, Vec3::Zero());
  }
  // thread 0 accumulates straight into the particles' arrays (zeroed at the start of
  // add_contacts, over the threads), the others into their own buffers, which are zero: allocated
  // so, and cleared by the sum that reads them (sum_threads)
  if (touching_.size() != threads) touching_.resize(threads);
  friction_.assign(threads, 0.0), viscous_.assign(threads, 0.0), elastic_.assign(threads, 0.0);
  virial_.assign(threads, Vec3::Zero());
}

void ForceLoop::add_contacts(Particles& p, NeighbourList& list, const ThreadSplit& split, const std::vector<Plane>& planes,
                             const shearperm::PeriodicBox& box, const Settings& s, double time, double dt, double ds_dt, bool parallel) {
  const std::size_t n = p.size();
  const bool reduced_damping_mass = s.damping_mass == DampingMass::reduced;
  // record the contact time as one dt per step in contact (the first force evaluation only starts it)
  const double record_dt = ds_dt > 0 ? dt : 0.0;
#pragma omp parallel if (parallel)
  {
    // force clear of thread 0's arrays, a share per thread (the loop's barrier: no thread adds before all are zero)
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) p.force[i] = Vec3::Zero(), p.torque[i] = Vec3::Zero();
    const auto tid = static_cast<std::size_t>(omp_get_thread_num());
    std::vector<Vec3>& fo = tid == 0 ? p.force : force_buffer_[tid];
    std::vector<Vec3>& to = tid == 0 ? p.torque : torque_buffer_[tid];
    double friction_sum = 0, viscous_sum = 0, elastic_sum = 0;  // thread-local: no false sharing
    Vec3 virial_sum = Vec3::Zero();
    // each thread takes the pairs of a contiguous range of first particles (ThreadSplit): which pairs
    // a thread sums, and in which order, does not depend on the listed pairs that do not touch, so
    // the skin and the rebuild schedule leave the results' bits alone
    const auto [first, last] = split.range(list.pairs, n, omp_get_thread_num(), omp_get_num_threads());
    if (s.contact_kernel == ContactKernel::vector) {
      const PairBatch batch{&p, &list, first, last, &box, mixed_.data(), materials_, s.tangential, s.damping,
                            reduced_damping_mass, s.record_contacts, time, record_dt, ds_dt, &fo, &to, &touching_[tid]};
      PairSums sums;
      add_pair_contacts_lanes(s.lane_isa, batch, sums);
      friction_sum += sums.friction, viscous_sum += sums.viscous, elastic_sum += sums.elastic, virial_sum += sums.virial;
    } else {
      for (std::size_t k = first; k < last; ++k) {
        const PairIndex pr = list.pairs[k];
        ContactState& st = list.state[k];
        ThorntonRandallState* tr = list.tr.empty() ? nullptr : &list.tr[k];
        const auto i = static_cast<std::size_t>(pr.i), j = static_cast<std::size_t>(pr.j);
        const Vec3 d = box.minimum_image_wrapped(p.position[j] - p.position[i]);
        const double reach = p.radius[i] + p.radius[j];
        if (d.squaredNorm() >= reach * reach) {  // most listed pairs are only near: no square root
          if (st.touching) release(st, tr);
          continue;
        }
        const ContactGeometry g = sphere_sphere(p.position[i], p.radius[i], p.position[i] + d, p.radius[j]);
        ContactInputs in{g,
                         relative_velocity(p.velocity[i], p.angular_velocity[i], g.arm_i, p.velocity[j], p.angular_velocity[j], g.arm_j),
                         2 * reduced(p.radius[i], p.radius[j]),
                         reduced_damping_mass ? reduced(p.mass[i], p.mass[j]) : std::min(p.mass[i], p.mass[j]),
                         pair_of(pair_parameters(p, i, j)),
                         ds_dt,
                         s.tangential,
                         s.damping};
        const ContactForce cf = contact_force(in, st, tr);
        st.touching = true;
        if (s.record_contacts) record_touch(list.history[k], g.overlap, st.normal_force, time, record_dt);
        fo[i] += cf.on_i, fo[j] -= cf.on_i;
        to[i] += g.arm_i.cross(cf.on_i), to[j] -= g.arm_j.cross(cf.on_i);
        friction_sum += cf.friction_work, viscous_sum += cf.viscous_work, elastic_sum += cf.elastic_energy;
        virial_sum += affine_term(d, g.normal, cf.hertz_force, st.tangential_force);
      }
    }
    // planes: each particle's own entries, no write conflicts
#pragma omp for schedule(static)
    for (std::int64_t ii = 0; ii < static_cast<std::int64_t>(n); ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      for (std::size_t k = 0; k < planes.size(); ++k) {
        ContactState& st = plane_state[k * n + i];
        ThorntonRandallState* tr = plane_tr.empty() ? nullptr : &plane_tr[k * n + i];
        const ContactGeometry g = sphere_plane(p.position[i], p.radius[i], planes[k].point, planes[k].normal);
        if (g.overlap <= 0) {
          if (st.touching) release(st, tr);
          continue;
        }
        const Vec3 zero = Vec3::Zero();  // the plane's velocity, spin and arm
        ContactInputs in{g,
                         relative_velocity(p.velocity[i], p.angular_velocity[i], g.arm_i, zero, zero, zero),
                         2 * p.radius[i],
                         p.mass[i],
                         pair_of(plane_mixed_[k][static_cast<std::size_t>(p.material[i])]),
                         ds_dt,
                         s.tangential,
                         s.damping};
        const ContactForce cf = contact_force(in, st, tr);
        st.touching = true;
        if (s.record_contacts) record_touch(plane_history[k * n + i], g.overlap, st.normal_force, time, record_dt);
        fo[i] += cf.on_i;
        to[i] += g.arm_i.cross(cf.on_i);
        friction_sum += cf.friction_work, viscous_sum += cf.viscous_work, elastic_sum += cf.elastic_energy;
      }
    }
    friction_[tid] = friction_sum, viscous_[tid] = viscous_sum, elastic_[tid] = elastic_sum, virial_[tid] = virial_sum;
  }
}

void ForceLoop::sum_threads(Particles& p, const Vec3& gravity, Energy& energy, bool parallel) {
  const std::size_t n = p.size();
  const int threads = threads_;
  auto& f = force_buffer_;
  auto& t = torque_buffer_;
  double el = 0;
#pragma omp parallel for schedule(static) if (parallel)
  for (std::size_t i = 0; i < n; ++i) {  // per particle, thread 0's sums, then the buffers in thread order
    // m g + thread 0's part, then the other threads' parts: (F_0 + m g) + F_1 ... is bit for bit
    // the order the sum had when thread 0 had a buffer too ((m g + F_0) + F_1: addition commutes)
    Vec3 fs = p.force[i] + p.mass[i] * gravity, ts = p.torque[i];
    for (int th = 1; th < threads; ++th) {  // every buffer, also of threads the runtime may not start
      Vec3& fb = f[static_cast<std::size_t>(th)][i];
      Vec3& tb = t[static_cast<std::size_t>(th)][i];
      fs += fb, ts += tb;
      fb = Vec3::Zero(), tb = Vec3::Zero();  // ready for the next evaluation, in this parallel pass
    }
    p.force[i] = fs, p.torque[i] = ts;
  }
  for (int th = 0; th < threads; ++th)
    energy.friction += friction_[static_cast<std::size_t>(th)], energy.viscous += viscous_[static_cast<std::size_t>(th)],
        el += elastic_[static_cast<std::size_t>(th)];
  energy.elastic = el;
  affine_virial_ = Vec3::Zero();
  for (const Vec3& v : virial_) affine_virial_ += v;
}

void ForceLoop::recompute_affine_virial(const Particles& p, const NeighbourList& list, const ThreadSplit& split,
                                        const shearperm::PeriodicBox& box, bool parallel) {
  // the pair loop's sum, in its order and over its threads' split (ThreadSplit::range), here one after the other
  const int parts = parallel ? omp_get_max_threads() : 1;
  Vec3 total = Vec3::Zero();
  for (int part = 0; part < parts; ++part) {
    Vec3 sum = Vec3::Zero();
    const auto [first, last] = split.range(list.pairs, p.size(), part, parts);
    for (std::size_t k = first; k < last; ++k) {
      const ContactState& st = list.state[k];
      if (!st.touching) continue;
      const auto i = static_cast<std::size_t>(list.pairs[k].i), j = static_cast<std::size_t>(list.pairs[k].j);
      const Vec3 d = box.minimum_image_wrapped(p.position[j] - p.position[i]);
      const ContactGeometry g = sphere_sphere(p.position[i], p.radius[i], p.position[i] + d, p.radius[j]);
      const double root = std::sqrt(2 * reduced(p.radius[i], p.radius[j]) * g.overlap);
      const HertzNormal h = hertz_normal(g.overlap, 2 * reduced(p.radius[i], p.radius[j]), pair_parameters(p, i, j).e_star, root);
      sum += affine_term(d, g.normal, h.force, st.tangential_force);
    }
    total += sum;
  }
  affine_virial_ = total;
}

}  // namespace shearperm::dem
