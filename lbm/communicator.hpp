#pragma once
// What the flow solver needs from the ranks of a domain-decomposed run, and nothing more: global
// sums and maxima, gathers of small integer lists at rank 0 and their broadcast, and the
// point-to-point exchange of halo populations (started, then waited for, so that the interior
// update runs in between). The LBM itself stays free of MPI: `lbm/mpi_communicator.hpp` implements
// this with MPI (optional at build time); `SerialCommunicator` is the one-rank case.
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <vector>

namespace shearperm::lbm {

/// One message of an exchange: `send_bytes` bytes at `send` go to rank `peer`, and `recv_bytes`
/// bytes from the same peer land at `recv`. Both buffers must stay alive until wait() returns.
struct Transfer {
  int peer = 0;
  int tag = 0;  // tells apart two messages between the same two ranks in one exchange
  const void* send = nullptr;
  std::size_t send_bytes = 0;
  void* recv = nullptr;
  std::size_t recv_bytes = 0;
};

class Communicator {
 public:
  virtual ~Communicator() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  /// In place on every rank: the element-wise sum (the order of the ranks' terms is the
  /// implementation's; with one rank the values are unchanged).
  virtual void sum(std::span<double> values) = 0;
  virtual void max(std::span<double> values) = 0;
  /// Every rank's `values` concatenated in rank order, on rank 0 (empty elsewhere).
  virtual std::vector<std::int64_t> gather_at_root(const std::vector<std::int64_t>& values) = 0;
  /// Rank 0's `values` on every rank.
  virtual void broadcast(std::vector<std::int64_t>& values) = 0;
  /// Posts the sends and receives of `transfers`; returns at once.
  virtual void start(std::span<const Transfer> transfers) = 0;
  /// Waits until every transfer of the last start() has completed.
  virtual void wait() = 0;
  void min(std::span<double> values) {
    for (double& v : values) v = -v;
    max(values);
    for (double& v : values) v = -v;
  }
  bool distributed() const { return size() > 1; }
};

/// One rank: reductions are the identity and there is nobody to exchange with.
class SerialCommunicator final : public Communicator {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  void sum(std::span<double>) override {}
  void max(std::span<double>) override {}
  std::vector<std::int64_t> gather_at_root(const std::vector<std::int64_t>& values) override { return values; }
  void broadcast(std::vector<std::int64_t>&) override {}
  void start(std::span<const Transfer> transfers) override {
    if (!transfers.empty()) throw std::logic_error("a one-rank run has no halo to exchange");
  }
  void wait() override {}
};

}  // namespace shearperm::lbm
