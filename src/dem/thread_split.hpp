#pragma once
// How a World shares its work between OpenMP threads, so that the same particles, settings and
// thread count give the same bits: each thread of the force loop takes the listed pairs of one
// contiguous range of first particles (ThreadSplit), writes into its own force buffers, and every
// sum over threads adds the threads' parts in thread order (ordered_sum). Nothing here throws.
#include <cstddef>
#include <type_traits>
#include <utility>
#include <vector>

#include <omp.h>

#include "core/neighbor_pairs.hpp"
#include "core/periodic_box.hpp"
#include "dem/particles.hpp"

namespace shearperm::dem {

/// Threads only pay off beyond a few thousand grains (fork and join cost more than a small step).
constexpr std::size_t kParallelParticlesMin = 2048;
inline bool parallel_worthwhile(std::size_t particles) { return particles >= kParallelParticlesMin; }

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

/// The first pair of `pairs` (sorted by i) whose i is `particle` or above.
std::size_t first_pair_from(const std::vector<shearperm::PairIndex>& pairs, std::size_t particle);

/// Which first particles each thread's part of the pair list holds. Planned once, at a World's
/// construction, from the grains as given (a resumed run builds the same World first, so it gets
/// the same split), and independent of the skin and of the rebuild schedule: which pairs a thread
/// sums, and in which order, must not depend on the listed pairs that do not touch.
class ThreadSplit {
 public:
  /// Equal shares of the pairs within a widened reach (r_i + r_j + 2 r_max, whatever the list's
  /// skin), one per thread of omp_get_max_threads() when `parallel`, else a single share.
  void plan(const Particles& p, const shearperm::PeriodicBox& box, double r_max, bool parallel);
  /// Part `part` of `parts` of `pairs` (sorted by i; `particles` grains): the pairs whose i lies in
  /// the part's share of the particles. For another number of parts than planned, equal shares of
  /// the particles.
  std::pair<std::size_t, std::size_t> range(const std::vector<shearperm::PairIndex>& pairs, std::size_t particles, int part, int parts) const;

 private:
  std::vector<std::size_t> first_;  // thread t's pairs have first particles in [first_[t], first_[t+1])
  int threads_ = 0;
};

}  // namespace shearperm::dem
