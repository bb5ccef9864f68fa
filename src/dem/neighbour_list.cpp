#include "dem/neighbour_list.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

namespace shearperm::dem {

std::vector<shearperm::PairIndex> interacting_pairs(const Particles& p, const shearperm::PeriodicBox& box, double skin) {
  std::vector<shearperm::PairIndex> pairs = shearperm::build_pairs(p.position, p.radius, box, skin);
  std::erase_if(pairs, [&p](const shearperm::PairIndex& pr) { return same_body(p, static_cast<std::size_t>(pr.i), static_cast<std::size_t>(pr.j)); });
  return pairs;
}

NeighbourList::NeighbourList(double skin, double r_max, bool thornton_randall, bool record_contacts)
    : skin_(skin), r_max_(r_max), thornton_randall_(thornton_randall), record_contacts_(record_contacts) {}

void NeighbourList::rebuild(const Particles& p, const shearperm::PeriodicBox& box) {
  std::vector<shearperm::PairIndex> fresh = interacting_pairs(p, box, skin_);
  std::vector<ContactState> states(fresh.size());
  std::vector<ThorntonRandallState> fresh_tr(thornton_randall_ ? fresh.size() : 0);
  std::vector<ContactHistory> fresh_history(record_contacts_ ? fresh.size() : 0);
  // carry the history of pairs still listed (both lists sorted); file the records of the others
  const auto file_record = [this](std::size_t a) {
    if (record_contacts_) fold_history(finished, pairs[a].i, pairs[a].j, history[a]);
  };
  std::size_t a = 0;
  for (std::size_t b = 0; b < fresh.size(); ++b) {
    while (a < pairs.size() && pairs[a] < fresh[b]) file_record(a++);
    if (a < pairs.size() && pairs[a] == fresh[b]) {
      states[b] = state[a];
      if (!fresh_tr.empty()) fresh_tr[b] = tr[a];
      if (!fresh_history.empty()) fresh_history[b] = history[a];
      ++a;
    }
  }
  for (; a < pairs.size(); ++a) file_record(a);
  pairs = std::move(fresh);
  state = std::move(states);
  tr = std::move(fresh_tr);
  history = std::move(fresh_history);
  built_at = p.position;
  built_stretch_ = Vec3::Ones();
}

bool NeighbourList::needs_rebuild(const std::vector<Vec3>& position, const shearperm::PeriodicBox& box, bool parallel) const {
  double moved = 0;
  const auto n = static_cast<std::int64_t>(position.size());
#pragma omp parallel for reduction(max : moved) schedule(static) if (parallel)
  for (std::int64_t i = 0; i < n; ++i)
    moved = std::max(moved, box.minimum_image_wrapped(position[static_cast<std::size_t>(i)] - built_at[static_cast<std::size_t>(i)]).squaredNorm());
  // the list holds while no pair can have closed its skin: each grain has moved by at most
  // √moved off its (cell-mapped) position at the build, and the cell's stretch since then,
  // ε = max |F_a - 1|, changes a separation of up to 2 r_max + skin by at most ε (2 r_max + skin)
  const double stretch = (built_stretch_ - Vec3::Ones()).cwiseAbs().maxCoeff();
  return 2 * std::sqrt(moved) + stretch * (2 * r_max_ + skin_) > skin_;
}

}  // namespace shearperm::dem
