#include "dem/thread_split.hpp"

#include <algorithm>

#include "dem/neighbour_list.hpp"

namespace shearperm::dem {

std::size_t first_pair_from(const std::vector<shearperm::PairIndex>& pairs, std::size_t particle) {
  const auto at = std::lower_bound(pairs.begin(), pairs.end(), particle,
                                   [](const shearperm::PairIndex& pr, std::size_t i) { return static_cast<std::size_t>(pr.i) < i; });
  return static_cast<std::size_t>(at - pairs.begin());
}

void ThreadSplit::plan(const Particles& p, const shearperm::PeriodicBox& box, double r_max, bool parallel) {
  // equal shares of the pairs within a widened reach (a skin of 2 r_max, whatever the list's: the
  // split must not depend on the skin), which counts the neighbours of a gas too. Equal shares of
  // the particles would not do: the pairs across the periodic face of the sort's slowest axis
  // (where it is periodic) all belong to the first particles (on the default scene's 8 mm depth
  // the first of two threads was ~16% slower)
  threads_ = parallel ? omp_get_max_threads() : 1;
  first_.assign(static_cast<std::size_t>(threads_) + 1, p.size());
  first_[0] = 0;
  const std::vector<shearperm::PairIndex> near = interacting_pairs(p, box, 2 * r_max);
  for (int t = 1; t < threads_ && !near.empty(); ++t)
    first_[static_cast<std::size_t>(t)] = static_cast<std::size_t>(near[near.size() * static_cast<std::size_t>(t) / static_cast<std::size_t>(threads_)].i);
}

std::pair<std::size_t, std::size_t> ThreadSplit::range(const std::vector<shearperm::PairIndex>& pairs, std::size_t particles, int part,
                                                       int parts) const {
  // the planned split, or, for another thread count than planned, equal shares of the particles
  const auto from = [&](int k) {
    if (k >= parts) return pairs.size();
    return first_pair_from(pairs, parts == threads_ ? first_[static_cast<std::size_t>(k)]
                                                    : particles * static_cast<std::size_t>(k) / static_cast<std::size_t>(parts));
  };
  return {from(part), from(part + 1)};
}

}  // namespace shearperm::dem
