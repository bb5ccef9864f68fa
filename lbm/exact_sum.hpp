#pragma once
// Sums whose bits do not depend on how the terms are split (over threads, blocks or MPI ranks):
// each term is rounded (toward zero) to a multiple of 2^-90 and added as a 128-bit integer, which is
// associative. Terms and sums must stay below 2^37 in magnitude; the rounding, 8e-28 absolute, lies
// far below a double's precision for the velocities, fluxes and dissipations summed here (a
// lattice velocity of 1e-9 keeps 1e-19 relative). This is what lets a run over several ranks
// give the one-rank k bit for bit.
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "lbm/communicator.hpp"

namespace shearperm::lbm {

__extension__ typedef __int128 Int128;  // GCC and Clang on 64-bit targets
__extension__ typedef unsigned __int128 UInt128;

/// Finite terms only: a non-finite one has no fixed-point value (callers test for it first).
class ExactSum {
 public:
  static constexpr int kFractionBits = 90;
  void add(double x) { acc_ += static_cast<Int128>(std::ldexp(x, kFractionBits)); }
  double value() const { return std::ldexp(static_cast<double>(acc_), -kFractionBits); }
  Int128 raw() const { return acc_; }
  void set_raw(Int128 v) { acc_ = v; }

 private:
  Int128 acc_ = 0;
};

namespace detail {
inline void push_halves(std::vector<std::int64_t>& out, UInt128 v) {
  out.push_back(static_cast<std::int64_t>(static_cast<std::uint64_t>(v >> 64)));
  out.push_back(static_cast<std::int64_t>(static_cast<std::uint64_t>(v)));
}
inline UInt128 from_halves(std::int64_t high, std::int64_t low) {
  return (static_cast<UInt128>(static_cast<std::uint64_t>(high)) << 64) | static_cast<std::uint64_t>(low);
}
}  // namespace detail

/// Every rank's sums added (in place, on every rank); collective. The 128-bit integers travel as
/// two 64-bit halves and are added at rank 0 (modular, exact while the true sum fits).
inline void sum_over_ranks(std::span<ExactSum> sums, Communicator& comm) {
  if (!comm.distributed()) return;
  std::vector<std::int64_t> halves;
  for (const ExactSum& s : sums) detail::push_halves(halves, static_cast<UInt128>(s.raw()));
  std::vector<std::int64_t> all = comm.gather_at_root(halves);
  if (comm.rank() == 0) {
    std::vector<UInt128> total(sums.size(), 0);
    for (std::size_t i = 0; i < all.size(); i += 2) total[(i / 2) % sums.size()] += detail::from_halves(all[i], all[i + 1]);
    all.clear();
    for (UInt128 t : total) detail::push_halves(all, t);
  }
  comm.broadcast(all);
  for (std::size_t i = 0; i < sums.size(); ++i) sums[i].set_raw(static_cast<Int128>(detail::from_halves(all[2 * i], all[2 * i + 1])));
}

}  // namespace shearperm::lbm
