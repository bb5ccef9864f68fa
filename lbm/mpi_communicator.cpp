#include "lbm/mpi_communicator.hpp"

#include <mpi.h>

#include <chrono>
#include <cstdio>
#include <thread>
#include <cstdlib>

#include "core/error.hpp"

namespace shearperm::lbm {
namespace {

class MpiCommunicator final : public Communicator {
  static constexpr int kTextTag = 30000;  // apart from the halo trades' tags (small integers); MPI allows at least 32767

 public:
  explicit MpiCommunicator(MPI_Comm comm) : comm_(comm) {
    MPI_Comm_rank(comm_, &rank_);
    MPI_Comm_size(comm_, &size_);
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  void sum(std::span<double> v) override { MPI_Allreduce(MPI_IN_PLACE, v.data(), static_cast<int>(v.size()), MPI_DOUBLE, MPI_SUM, comm_); }
  void max(std::span<double> v) override { MPI_Allreduce(MPI_IN_PLACE, v.data(), static_cast<int>(v.size()), MPI_DOUBLE, MPI_MAX, comm_); }
  std::vector<std::int64_t> gather_at_root(const std::vector<std::int64_t>& values) override {
    const int mine = static_cast<int>(values.size());
    std::vector<int> counts(static_cast<std::size_t>(size_)), offsets(static_cast<std::size_t>(size_), 0);
    MPI_Gather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm_);
    std::vector<std::int64_t> all;
    if (rank_ == 0) {
      for (int r = 1; r < size_; ++r) offsets[static_cast<std::size_t>(r)] = offsets[static_cast<std::size_t>(r - 1)] + counts[static_cast<std::size_t>(r - 1)];
      all.resize(static_cast<std::size_t>(offsets.back() + counts.back()));
    }
    MPI_Gatherv(values.data(), mine, MPI_INT64_T, all.data(), counts.data(), offsets.data(), MPI_INT64_T, 0, comm_);
    return all;
  }
  void broadcast(std::vector<std::int64_t>& values) override {
    long long count = static_cast<long long>(values.size());
    MPI_Bcast(&count, 1, MPI_LONG_LONG, 0, comm_);
    values.resize(static_cast<std::size_t>(count));
    MPI_Bcast(values.data(), static_cast<int>(count), MPI_INT64_T, 0, comm_);
  }
  void start(std::span<const Transfer> transfers) override {
    requests_.clear();
    for (const Transfer& t : transfers) {
      MPI_Request q;
      if (t.recv_bytes > 0) {
        MPI_Irecv(t.recv, static_cast<int>(t.recv_bytes), MPI_BYTE, t.peer, t.tag, comm_, &q);
        requests_.push_back(q);
      }
      if (t.send_bytes > 0) {
        MPI_Isend(t.send, static_cast<int>(t.send_bytes), MPI_BYTE, t.peer, t.tag, comm_, &q);
        requests_.push_back(q);
      }
    }
  }
  void wait() override {
    MPI_Waitall(static_cast<int>(requests_.size()), requests_.data(), MPI_STATUSES_IGNORE);
    requests_.clear();
  }
  void send_text(int peer, const std::string& text) override {
    MPI_Request q;
    MPI_Isend(text.data(), static_cast<int>(text.size()), MPI_CHAR, peer, kTextTag, comm_, &q);
    for (int polls = 0, done = 0;; ++polls) {  // a large message waits for its receiver: sleep, do not spin
      MPI_Test(&q, &done, MPI_STATUS_IGNORE);
      if (done) return;
      if (polls > 100) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  std::optional<TextMessage> poll_text(int source) override {
    int waiting = 0;
    MPI_Status status;
    MPI_Iprobe(source == kAnyRank ? MPI_ANY_SOURCE : source, kTextTag, comm_, &waiting, &status);
    if (!waiting) return std::nullopt;
    int count = 0;
    MPI_Get_count(&status, MPI_CHAR, &count);
    TextMessage m{status.MPI_SOURCE, std::string(static_cast<std::size_t>(count), '\0')};
    MPI_Recv(m.text.data(), count, MPI_CHAR, status.MPI_SOURCE, kTextTag, comm_, MPI_STATUS_IGNORE);
    return m;
  }

 private:
  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
  std::vector<MPI_Request> requests_;
};

}  // namespace

MpiSession::MpiSession() {
  if (!launched_by_mpi()) {
    world_ = std::make_unique<SerialCommunicator>();
    return;
  }
  int provided = 0;
  // only the main thread calls MPI, outside the OpenMP regions
  if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) throw RuntimeError("MPI_Init_thread failed");
  active_ = true;
  world_ = std::make_unique<MpiCommunicator>(MPI_COMM_WORLD);
}

MpiSession::~MpiSession() {
  if (active_) MPI_Finalize();
}

Communicator& MpiSession::world() { return *world_; }

void MpiSession::abort_all(const std::string& message, int exit_code) {
  // the same bad input fails every rank alike: rank 0 speaks and ends the job, while the others
  // wait a moment, so that one line comes out; a failure of one rank alone is printed by it
  if (active_ && world_->rank() != 0) std::this_thread::sleep_for(std::chrono::milliseconds(500));
  std::fprintf(stderr, "%s\n", message.c_str());
  std::fflush(stderr);
  if (active_) MPI_Abort(MPI_COMM_WORLD, exit_code);
  std::exit(exit_code);
}

}  // namespace shearperm::lbm
