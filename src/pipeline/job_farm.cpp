#include "pipeline/job_farm.hpp"

#include <chrono>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <fmt/format.h>
#include <omp.h>

#include "core/error.hpp"

namespace shearperm::pipeline {
namespace {

using nlohmann::json;

/// A job that threw: which, where, and whether it was bad input.
struct Failure {
  std::size_t job = 0;
  std::string error;
  bool input = false;
  json to_json() const { return {{"job", job}, {"error", error}, {"input", input}}; }
};

/// This rank's running jobs, one thread each (the calling thread only hands out and collects).
class LocalJobs {
 public:
  struct Finished {
    std::size_t job = 0;
    json result;
    std::optional<Failure> failure;
  };

  LocalJobs(const FarmSpec& spec, const std::function<json(std::size_t)>& job) : spec_(spec), job_(job) {}
  ~LocalJobs() {
    for (std::thread& t : threads_) t.join();
  }
  LocalJobs(const LocalJobs&) = delete;
  LocalJobs& operator=(const LocalJobs&) = delete;

  void start(std::size_t i) {
    std::lock_guard<std::mutex> g(lock_);
    ++running_;
    threads_.emplace_back([this, i] {
      omp_set_num_threads(spec_.threads_per_job);
      Finished f{i, json(), std::nullopt};
      try {
        f.result = job_(i);
      } catch (const InputError& e) {
        f.failure = Failure{i, e.what(), true};
      } catch (const std::exception& e) {
        f.failure = Failure{i, e.what(), false};
      }
      std::lock_guard<std::mutex> done(lock_);
      finished_.push_back(std::move(f));
    });
  }
  /// Started and not yet taken.
  int running() const {
    std::lock_guard<std::mutex> g(lock_);
    return running_;
  }
  bool has_room() const { return running() < spec_.slots; }
  /// The jobs finished since the last call.
  std::vector<Finished> take() {
    std::lock_guard<std::mutex> g(lock_);
    std::vector<Finished> out = std::move(finished_);
    finished_.clear();
    running_ -= static_cast<int>(out.size());
    return out;
  }

 private:
  const FarmSpec spec_;
  const std::function<json(std::size_t)>& job_;
  mutable std::mutex lock_;
  std::vector<std::thread> threads_;
  std::vector<Finished> finished_;
  int running_ = 0;
};

void rest() { std::this_thread::sleep_for(std::chrono::milliseconds(1)); }

// Messages, as JSON text. Follower -> leader: {"done": [[job, result], ...], "failed": {job, error,
// input} (once), "want": jobs it has room for} or {"last": true} when it stops. Leader -> follower,
// one reply per message but the last: {"jobs": [job, ...]} (none when it asked for some: no more).

std::vector<long> lead(lbm::Communicator& ranks, const std::vector<std::size_t>& todo, const FarmSpec& spec, const std::function<json(std::size_t)>& job,
          const std::function<void(std::size_t, const json&)>& store) {
  std::deque<std::size_t> queue(todo.begin(), todo.end());
  std::vector<long> ran_by(static_cast<std::size_t>(ranks.size()), 0);
  std::optional<std::pair<int, Failure>> first_failure;
  const auto failed = [&](int rank, const Failure& f) {
    if (!first_failure) first_failure = {rank, f};
    queue.clear();  // hand out nothing more; the started jobs finish
  };
  LocalJobs local(spec, job);
  for (int open = ranks.size() - 1; open > 0 || local.running() > 0 || !queue.empty();) {
    bool busy = false;
    while (std::optional<lbm::TextMessage> m = ranks.poll_text(lbm::kAnyRank)) {
      busy = true;
      const json msg = json::parse(m->text);
      for (const json& d : msg.value("done", json::array())) store(d.at(0).get<std::size_t>(), d.at(1)), ++ran_by[static_cast<std::size_t>(m->source)];
      if (msg.contains("failed"))
        failed(m->source, {msg["failed"].at("job").get<std::size_t>(), msg["failed"].at("error").get<std::string>(), msg["failed"].at("input").get<bool>()});
      if (msg.value("last", false)) {
        --open;
        continue;
      }
      json jobs = json::array();
      for (int want = msg.value("want", 0); want > 0 && !queue.empty(); --want) jobs.push_back(queue.front()), queue.pop_front();
      ranks.send_text(m->source, json{{"jobs", jobs}}.dump());
    }
    for (LocalJobs::Finished& f : local.take()) {
      busy = true;
      if (f.failure)
        failed(0, *f.failure);
      else
        store(f.job, f.result), ++ran_by[0];
    }
    for (; local.has_room() && !queue.empty(); busy = true) local.start(queue.front()), queue.pop_front();
    if (!busy) rest();
  }
  if (!first_failure) return ran_by;
  const auto& [rank, f] = *first_failure;
  const std::string what = fmt::format("rank {}: {}", rank, f.error);
  if (f.input) throw InputError(what);
  throw RuntimeError(what);
}

void follow(lbm::Communicator& ranks, const FarmSpec& spec, const std::function<json(std::size_t)>& job) {
  LocalJobs local(spec, job);
  json done = json::array();
  std::optional<Failure> failure;
  bool failure_sent = false, no_more = false, awaiting_reply = false;
  int asked = 0;
  for (;;) {
    bool busy = false;
    for (LocalJobs::Finished& f : local.take()) {
      busy = true;
      if (!f.failure)
        done.push_back(json::array({f.job, std::move(f.result)}));
      else if (!failure)
        failure = f.failure, no_more = true;
    }
    if (awaiting_reply) {
      if (std::optional<lbm::TextMessage> reply = ranks.poll_text(0)) {
        busy = true, awaiting_reply = false;
        const json jobs = json::parse(reply->text).at("jobs");
        if (jobs.empty() && asked > 0) no_more = true;
        for (const json& i : jobs) local.start(i.get<std::size_t>());
      }
    } else {
      const int want = no_more ? 0 : spec.slots - local.running();
      if (want > 0 || !done.empty() || (failure && !failure_sent)) {
        json msg{{"done", std::move(done)}, {"want", want}};
        if (failure && !failure_sent) msg["failed"] = failure->to_json(), failure_sent = true;
        ranks.send_text(0, msg.dump());
        done = json::array(), awaiting_reply = true, asked = want, busy = true;
      } else if (no_more && local.running() == 0) {
        ranks.send_text(0, json{{"last", true}}.dump());
        return;
      }
    }
    if (!busy) rest();
  }
}

}  // namespace

std::vector<long> farm_jobs(lbm::Communicator& ranks, const std::vector<std::size_t>& todo, const FarmSpec& spec, const std::function<json(std::size_t)>& job,
                            const std::function<void(std::size_t, const json&)>& store) {
  if (ranks.rank() == 0) return lead(ranks, todo, spec, job, store);
  follow(ranks, spec, job);
  return {};
}

}  // namespace shearperm::pipeline
