#pragma once
// What the flow solver needs from the ranks of a domain-decomposed run: global sums and maxima,
// gathers of small integer lists at rank 0 and their broadcast, and the point-to-point exchange of
// halo populations (started, then waited for, so that the interior update runs in between); and
// what the campaign's job farm needs (pipeline/job_farm.hpp): text messages between two ranks,
// waited for politely (a rank with nothing to do sleeps between polls instead of spinning on a core
// that another rank's work needs). The LBM itself stays free of MPI: `lbm/mpi_communicator.hpp`
// implements this with MPI (optional at build time); `SerialCommunicator` is the one-rank case.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <thread>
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

/// A text message and the rank that sent it.
struct TextMessage {
  int source = 0;
  std::string text;
};

/// poll_text / receive_text from whichever rank sent first.
inline constexpr int kAnyRank = -1;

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
  /// Sends `text` to rank `peer`; returns once it is on its way (sleeping between polls meanwhile).
  virtual void send_text(int peer, const std::string& text) = 0;
  /// The first text message waiting from `source` (kAnyRank: from any rank), or none; never blocks.
  /// Messages between two ranks arrive in the order they were sent.
  virtual std::optional<TextMessage> poll_text(int source) = 0;
  /// Waits for a message from `source`, sleeping a millisecond between polls once the first
  /// hundred have found nothing.
  TextMessage receive_text(int source) {
    for (int polls = 0;; ++polls) {
      if (std::optional<TextMessage> m = poll_text(source)) return std::move(*m);
      if (polls > 100) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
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
  void send_text(int, const std::string&) override { throw std::logic_error("a one-rank run has nobody to send to"); }
  std::optional<TextMessage> poll_text(int) override { throw std::logic_error("a one-rank run has nobody to hear from"); }
};

}  // namespace shearperm::lbm
