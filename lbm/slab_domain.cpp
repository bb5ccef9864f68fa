#include "lbm/slab_domain.hpp"

#include <algorithm>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>
#include <tuple>

#include "lbm/d3q19.hpp"

namespace shearperm::lbm {

std::vector<std::int64_t> balanced_slabs(const std::vector<std::int64_t>& per_layer, int ranks) {
  const auto layers = static_cast<std::int64_t>(per_layer.size());
  if (ranks < 1 || layers < ranks)
    throw std::invalid_argument(std::to_string(ranks) + " ranks for " + std::to_string(layers) + " layers: each rank needs at least one layer");
  std::vector<std::int64_t> prefix(per_layer.size() + 1, 0);
  std::partial_sum(per_layer.begin(), per_layer.end(), prefix.begin() + 1);
  const double total = static_cast<double>(prefix.back());
  std::vector<std::int64_t> bounds{0};
  for (int r = 1; r < ranks; ++r) {
    // the first layer boundary at which the running sum reaches r/ranks of the total, leaving
    // every slab at least one layer
    const double target = total * r / ranks;
    std::int64_t b = bounds.back() + 1;
    while (b < layers - (ranks - r) && static_cast<double>(prefix[static_cast<std::size_t>(b)]) < target) ++b;
    bounds.push_back(b);
  }
  bounds.push_back(layers);
  for (int r = 0; r < ranks; ++r)
    if (prefix[static_cast<std::size_t>(bounds[r + 1])] == prefix[static_cast<std::size_t>(bounds[r])])
      throw std::invalid_argument("rank " + std::to_string(r) + " of " + std::to_string(ranks) + " would hold no fluid node (layers " +
                                  std::to_string(bounds[r]) + "-" + std::to_string(bounds[r + 1] - 1) + "): run on fewer ranks");
  return bounds;
}

std::vector<std::int64_t> pores_per_layer(const std::array<std::int64_t, 3>& n, const std::vector<std::uint8_t>& mask, int axis) {
  std::vector<std::int64_t> count(static_cast<std::size_t>(n[axis]), 0);
  for (std::int64_t k = 0; k < n[2]; ++k)
    for (std::int64_t j = 0; j < n[1]; ++j)
      for (std::int64_t i = 0; i < n[0]; ++i) {
        const std::int64_t x[3] = {i, j, k};
        count[static_cast<std::size_t>(x[axis])] += mask[static_cast<std::size_t>(i + n[0] * (j + n[1] * k))] == 0;
      }
  return count;
}

Slab balanced_slab(const std::array<std::int64_t, 3>& n, const std::vector<std::uint8_t>& mask, int axis, int rank, int ranks) {
  const std::vector<std::int64_t> bounds = balanced_slabs(pores_per_layer(n, mask, axis), ranks);
  Slab s;
  s.axis = axis, s.whole = n, s.rank = rank, s.ranks = ranks;
  s.first = bounds[static_cast<std::size_t>(rank)], s.last = bounds[static_cast<std::size_t>(rank) + 1];
  return s;
}

std::vector<std::uint8_t> slab_layers(const Slab& slab, const std::vector<std::uint8_t>& mask) {
  const std::array<std::int64_t, 3>& n = slab.whole;
  std::vector<std::uint8_t> out;
  out.reserve(static_cast<std::size_t>(n[0] * n[1] * n[2] / n[slab.axis] * slab.layers()));
  for (std::int64_t k = 0; k < n[2]; ++k)
    for (std::int64_t j = 0; j < n[1]; ++j)
      for (std::int64_t i = 0; i < n[0]; ++i) {
        const std::int64_t x[3] = {i, j, k};
        if (x[slab.axis] >= slab.first && x[slab.axis] < slab.last) out.push_back(mask[static_cast<std::size_t>(i + n[0] * (j + n[1] * k))]);
      }
  return out;
}

namespace {

/// The global voxel index of a local node (wrapped along the slab axis), which both ranks of a
/// link compute alike.
std::int64_t global_voxel(const FluidDomain& d, std::size_t node) {
  std::array<std::int64_t, 3> x = d.global_position(node);
  const int a = d.split_axis;
  x[a] = (x[a] % d.whole[a] + d.whole[a]) % d.whole[a];
  return x[0] + d.whole[0] * (x[1] + d.whole[1] * x[2]);
}

/// `d` with its nodes in the order `order` (new -> old), upstream entries and open links renumbered.
FluidDomain reordered(const FluidDomain& d, const std::vector<std::int32_t>& order) {
  const std::size_t N = d.nodes();
  std::vector<std::int32_t> new_of_old(N, -1);
  for (std::size_t i = 0; i < order.size(); ++i) new_of_old[static_cast<std::size_t>(order[i])] = static_cast<std::int32_t>(i);
  FluidDomain r = d;
  r.voxel_of_node.resize(order.size());
  r.upstream.assign(kQ * order.size(), -1);
  for (std::size_t i = 0; i < order.size(); ++i) {
    const auto old = static_cast<std::size_t>(order[i]);
    r.voxel_of_node[i] = d.voxel_of_node[old];
    for (int q = 0; q < kQ; ++q) {
      const std::int32_t up = d.upstream[q * N + old];
      r.upstream[q * order.size() + i] = up >= 0 ? new_of_old[static_cast<std::size_t>(up)] : -1;
    }
  }
  for (OpenLink& l : r.open_links)
    l.node = new_of_old[static_cast<std::size_t>(l.node)], l.reference = new_of_old[static_cast<std::size_t>(l.reference)];
  return r;
}

}  // namespace

FluidDomain build_slab_domain(const Slab& slab, const std::vector<std::uint8_t>& mask, const std::array<bool, 3>& periodic, int open_axis) {
  const int a = slab.axis;
  const std::int64_t below = slab.has_halo_below() ? 1 : 0, above = slab.has_halo_above() ? 1 : 0;
  std::array<std::int64_t, 3> n = slab.owned_dimensions();
  n[a] += below + above;
  if (static_cast<std::int64_t>(mask.size()) != n[0] * n[1] * n[2]) throw std::invalid_argument("slab mask size differs from its layers");
  std::array<bool, 3> local_periodic = periodic;
  if (slab.ranks > 1) local_periodic[a] = false;  // across the slab's faces the halo carries the wrap
  FluidDomain d = build_fluid_domain(n, mask, local_periodic, open_axis);
  d.whole = slab.whole;
  d.split_axis = a;
  d.first_layer = slab.first - below;
  d.periodic = periodic;
  if (slab.ranks == 1) return d;

  // node classes: owned interior (reads no halo), owned boundary, halo
  const std::size_t N = d.nodes();
  auto layer = [&](std::size_t node) {
    const std::int64_t v = d.voxel_of_node[node];
    const std::int64_t x[3] = {v % n[0], (v / n[0]) % n[1], v / (n[0] * n[1])};
    return x[a];
  };
  auto is_halo = [&](std::size_t node) { return layer(node) < below || layer(node) >= below + slab.layers(); };
  std::vector<std::int32_t> interior, boundary, halo;
  for (std::size_t node = 0; node < N; ++node) {
    if (is_halo(node)) {
      halo.push_back(static_cast<std::int32_t>(node));
      continue;
    }
    bool reads_halo = false;
    for (int q = 0; q < kQ && !reads_halo; ++q) {
      const std::int32_t up = d.upstream[q * N + node];
      reads_halo = up >= 0 && is_halo(static_cast<std::size_t>(up));
    }
    (reads_halo ? boundary : interior).push_back(static_cast<std::int32_t>(node));
  }
  std::vector<std::int32_t> order = interior;
  order.insert(order.end(), boundary.begin(), boundary.end());
  order.insert(order.end(), halo.begin(), halo.end());
  // open links through a halo layer's outer face are not pressure faces: only the owned nodes keep theirs
  std::erase_if(d.open_links, [&](const OpenLink& l) { return is_halo(static_cast<std::size_t>(l.node)); });
  FluidDomain r = reordered(d, order);
  r.interior = interior.size();
  r.updated = interior.size() + boundary.size();

  // the links that cross a slab face, keyed by (global voxel of the node whose slot travels, q)
  const std::size_t M = r.nodes();
  auto halo_rank = [&](std::size_t node) {
    const std::int64_t v = r.voxel_of_node[node];
    const std::int64_t x[3] = {v % n[0], (v / n[0]) % n[1], v / (n[0] * n[1])};
    return x[a] < below ? slab.rank_below() : slab.rank_above();
  };
  using Entry = std::tuple<std::int64_t, int, std::uint32_t>;  // key voxel, q, slot
  std::map<int, std::pair<std::vector<Entry>, std::vector<Entry>>> lists;  // peer -> (owned, halo)
  for (std::size_t node = 0; node < M; ++node)
    for (int q = 0; q < kQ; ++q) {
      const std::int32_t up = r.upstream[q * M + node];
      if (up < 0) continue;
      const auto u = static_cast<std::size_t>(up);
      const bool node_halo = node >= r.updated, up_halo = u >= r.updated;
      if (!node_halo && up_halo)  // our node streams in from the peer's: we receive that slot
        lists[halo_rank(u)].second.emplace_back(global_voxel(r, u), q, static_cast<std::uint32_t>(opposite(q) * M + u));
      else if (node_halo && !up_halo)  // the peer's node streams in from ours: we send ours
        lists[halo_rank(node)].first.emplace_back(global_voxel(r, u), q, static_cast<std::uint32_t>(opposite(q) * M + u));
    }
  for (auto& [peer, pair] : lists) {
    std::sort(pair.first.begin(), pair.first.end());
    std::sort(pair.second.begin(), pair.second.end());
    HaloPeer p;
    p.rank = peer;
    for (const Entry& e : pair.first) p.owned_slots.push_back(std::get<2>(e));
    for (const Entry& e : pair.second) p.halo_slots.push_back(std::get<2>(e));
    r.peers.push_back(std::move(p));
  }
  return r;
}

}  // namespace shearperm::lbm
