#include "lbm/slab_percolation.hpp"

#include <algorithm>
#include <stdexcept>
#include <unordered_map>

#include "lbm/d3q19.hpp"

namespace shearperm::lbm {
namespace {

constexpr int kRankShift = 40;  // global label = rank << 40 | local label

std::int64_t layer_size(const Slab& s) {
  const std::array<std::int64_t, 3> n = s.owned_dimensions();
  return n[0] * n[1] * n[2] / n[s.axis];
}

/// The voxels of one layer of `n` along `axis`, in x-fastest order.
template <class F>
void for_layer(const std::array<std::int64_t, 3>& n, int axis, std::int64_t layer, F visit) {
  for (std::int64_t k = 0; k < n[2]; ++k)
    for (std::int64_t j = 0; j < n[1]; ++j)
      for (std::int64_t i = 0; i < n[0]; ++i) {
        const std::int64_t x[3] = {i, j, k};
        if (x[axis] == layer) visit(i + n[0] * (j + n[1] * k));
      }
}

/// The layer `layer` of `values` (x fastest over `n`), in for_layer's order.
template <class V>
std::vector<V> layer_of(const std::array<std::int64_t, 3>& n, int axis, std::int64_t layer, const std::vector<V>& values) {
  std::vector<V> out;
  for_layer(n, axis, layer, [&](std::int64_t v) { out.push_back(values[static_cast<std::size_t>(v)]); });
  return out;
}

/// Connected pore components of the slab through the 18 D3Q19 links (lateral axes wrap where
/// periodic, the slab axis does not); -1 for solid.
std::vector<std::int64_t> label_pores(const std::array<std::int64_t, 3>& n, const std::vector<std::uint8_t>& mask, int axis,
                                      const std::array<bool, 3>& periodic, std::int64_t base) {
  std::vector<std::int64_t> label(mask.size(), -1), stack;
  std::int64_t next = 0;
  for (std::size_t seed = 0; seed < mask.size(); ++seed) {
    if (mask[seed] || label[seed] >= 0) continue;
    label[seed] = base + next;
    stack.push_back(static_cast<std::int64_t>(seed));
    while (!stack.empty()) {
      const std::int64_t v = stack.back();
      stack.pop_back();
      const std::int64_t x[3] = {v % n[0], (v / n[0]) % n[1], v / (n[0] * n[1])};
      for (int q = 1; q < kQ; ++q) {
        std::int64_t y[3];
        bool inside = true;
        for (int c = 0; c < 3; ++c) {
          y[c] = x[c] + kC[q][c];
          if (y[c] < 0 || y[c] >= n[c]) {
            inside = inside && periodic[c] && c != axis;
            y[c] = (y[c] + n[c]) % n[c];
          }
        }
        const auto w = static_cast<std::size_t>(y[0] + n[0] * (y[1] + n[1] * y[2]));
        if (!inside || mask[w] || label[w] >= 0) continue;
        label[w] = base + next;
        stack.push_back(static_cast<std::int64_t>(w));
      }
    }
    ++next;
  }
  return label;
}

/// Sends `up` to the rank above and `down` to the rank below (where they exist), returns what
/// arrives from below and from above (empty where there is no neighbour).
template <class V>
std::pair<std::vector<V>, std::vector<V>> trade_layers(const Slab& s, const std::vector<V>& down, const std::vector<V>& up, Communicator& comm) {
  std::vector<V> from_below, from_above;
  std::vector<Transfer> t;
  const std::size_t bytes = static_cast<std::size_t>(layer_size(s)) * sizeof(V);
  if (s.has_halo_below()) from_below.resize(static_cast<std::size_t>(layer_size(s)));
  if (s.has_halo_above()) from_above.resize(static_cast<std::size_t>(layer_size(s)));
  // tag 0 travels up, tag 1 down; with two ranks and a wrap, both go to the same peer
  if (s.has_halo_above()) t.push_back(Transfer{s.rank_above(), 0, up.data(), bytes, nullptr, 0});
  if (s.has_halo_below()) t.push_back(Transfer{s.rank_below(), 1, down.data(), bytes, nullptr, 0});
  if (s.has_halo_below()) t.push_back(Transfer{s.rank_below(), 0, nullptr, 0, from_below.data(), bytes});
  if (s.has_halo_above()) t.push_back(Transfer{s.rank_above(), 1, nullptr, 0, from_above.data(), bytes});
  comm.start(t);
  comm.wait();
  return {from_below, from_above};
}

/// Rank 0: the labels among `message` (every rank's: pairs joined across a face, then inlet labels,
/// then outlet labels, each list led by its length) that join inlet to outlet, sorted.
std::vector<std::int64_t> percolating_labels(const std::vector<std::int64_t>& message) {
  std::unordered_map<std::int64_t, std::size_t> index;
  std::vector<std::size_t> parent;
  std::vector<unsigned char> faces;  // bit 0: inlet, bit 1: outlet
  auto id = [&](std::int64_t label) {
    auto [it, fresh] = index.emplace(label, parent.size());
    if (fresh) parent.push_back(parent.size()), faces.push_back(0);
    return it->second;
  };
  auto root = [&](std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (std::size_t at = 0; at < message.size();) {
    const auto pairs = static_cast<std::size_t>(message[at++]);
    for (std::size_t p = 0; p < pairs; ++p, at += 2) parent[root(id(message[at]))] = root(id(message[at + 1]));
    for (unsigned char face = 1; face <= 2; ++face) {
      const auto count = static_cast<std::size_t>(message[at++]);
      for (std::size_t i = 0; i < count; ++i) faces[id(message[at++])] |= face;
    }
  }
  for (std::size_t i = 0; i < parent.size(); ++i) faces[root(i)] |= faces[i];
  std::vector<std::int64_t> kept;
  for (const auto& [label, i] : index)
    if (faces[root(i)] == 3) kept.push_back(label);
  std::sort(kept.begin(), kept.end());
  return kept;
}

}  // namespace

PercolatingPores keep_percolating_pores(const Slab& s, const std::vector<std::uint8_t>& mask, const std::array<bool, 3>& periodic,
                                        Communicator& comm) {
  const std::array<std::int64_t, 3> n = s.owned_dimensions();
  if (static_cast<std::int64_t>(mask.size()) != n[0] * n[1] * n[2]) throw std::invalid_argument("slab mask size differs from its layers");
  if (s.ranks == 1) return keep_percolating_pores(n, mask, s.axis, periodic);
  const int a = s.axis;
  const std::vector<std::int64_t> label = label_pores(n, mask, a, periodic, static_cast<std::int64_t>(s.rank) << kRankShift);
  // the flow axis never wraps here: only the faces between consecutive slabs join labels
  Slab open = s;
  open.wraps = false;
  const auto [below, above] = trade_layers(open, layer_of(n, a, 0, label), layer_of(n, a, n[a] - 1, label), comm);
  std::vector<std::int64_t> message{0};
  if (!below.empty()) {  // pairs across our lower face: our first layer to the last layer below
    const std::vector<std::int64_t> ours = layer_of(n, a, 0, label);
    std::array<std::int64_t, 3> m = n;
    m[a] = 1;  // one layer, indexed laterally
    for (std::size_t i = 0; i < ours.size(); ++i) {
      if (ours[i] < 0) continue;
      const std::int64_t x[3] = {static_cast<std::int64_t>(i) % m[0], (static_cast<std::int64_t>(i) / m[0]) % m[1],
                                 static_cast<std::int64_t>(i) / (m[0] * m[1])};
      for (int q = 1; q < kQ; ++q) {
        if (kC[q][a] != -1) continue;
        std::int64_t y[3];
        bool inside = true;
        for (int c = 0; c < 3; ++c) {
          y[c] = c == a ? 0 : x[c] + kC[q][c];
          if (y[c] < 0 || y[c] >= m[c]) inside = inside && periodic[c], y[c] = (y[c] + m[c]) % m[c];
        }
        const std::int64_t other = below[static_cast<std::size_t>(y[0] + m[0] * (y[1] + m[1] * y[2]))];
        if (!inside || other < 0) continue;
        message.push_back(ours[i]), message.push_back(other), ++message[0];
      }
    }
  }
  for (const bool inlet : {true, false}) {  // labels on the inlet face (rank 0) and outlet face (the last rank)
    std::vector<std::int64_t> on_face;
    if (inlet ? s.first == 0 : s.last == s.whole[a])
      for (std::int64_t l : layer_of(n, a, inlet ? 0 : n[a] - 1, label))
        if (l >= 0) on_face.push_back(l);
    std::sort(on_face.begin(), on_face.end());
    on_face.erase(std::unique(on_face.begin(), on_face.end()), on_face.end());
    message.push_back(static_cast<std::int64_t>(on_face.size()));
    message.insert(message.end(), on_face.begin(), on_face.end());
  }
  std::vector<std::int64_t> kept = comm.gather_at_root(message);
  if (comm.rank() == 0) kept = percolating_labels(kept);
  comm.broadcast(kept);
  PercolatingPores out;
  out.solid = mask;
  double counts[2] = {0, 0};  // kept, removed
  for (std::size_t v = 0; v < mask.size(); ++v) {
    if (mask[v]) continue;
    const bool keep = std::binary_search(kept.begin(), kept.end(), label[v]);
    if (!keep) out.solid[v] = 255;
    counts[keep ? 0 : 1] += 1;
  }
  comm.sum(counts);
  out.kept = static_cast<std::int64_t>(counts[0]), out.removed = static_cast<std::int64_t>(counts[1]);
  return out;
}

std::vector<std::uint8_t> with_halo_layers(const Slab& s, std::vector<std::uint8_t> mask, Communicator& comm) {
  const std::array<std::int64_t, 3> n = s.owned_dimensions();
  const int a = s.axis;
  if (s.ranks == 1) return mask;
  const auto [below, above] = trade_layers(s, layer_of(n, a, 0, mask), layer_of(n, a, n[a] - 1, mask), comm);
  std::array<std::int64_t, 3> m = n;
  m[a] += (below.empty() ? 0 : 1) + (above.empty() ? 0 : 1);
  const std::int64_t shift = below.empty() ? 0 : 1;
  std::vector<std::uint8_t> out(static_cast<std::size_t>(m[0] * m[1] * m[2]), 255);
  for (std::int64_t k = 0; k < n[2]; ++k)
    for (std::int64_t j = 0; j < n[1]; ++j)
      for (std::int64_t i = 0; i < n[0]; ++i) {
        std::int64_t y[3] = {i, j, k};
        y[a] += shift;
        out[static_cast<std::size_t>(y[0] + m[0] * (y[1] + m[1] * y[2]))] = mask[static_cast<std::size_t>(i + n[0] * (j + n[1] * k))];
      }
  auto place = [&](const std::vector<std::uint8_t>& layer, std::int64_t at) {
    std::size_t i = 0;
    for_layer(m, a, at, [&](std::int64_t v) { out[static_cast<std::size_t>(v)] = layer[i++]; });
  };
  if (!below.empty()) place(below, 0);
  if (!above.empty()) place(above, m[a] - 1);
  return out;
}

}  // namespace shearperm::lbm
