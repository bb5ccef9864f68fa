#include "pipeline/job_queue.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include <omp.h>

namespace shearperm::pipeline {

void run_jobs(std::size_t count, int workers, const std::function<void(std::size_t)>& job, const std::function<void(std::size_t, std::size_t)>& progress,
              bool share_cores, int usable_cores) {
  const std::size_t cores = usable_cores > 0 ? static_cast<std::size_t>(usable_cores) : std::max(1u, std::thread::hardware_concurrency());
  const std::size_t threads = std::max<std::size_t>(1, std::min<std::size_t>(count, workers > 0 ? static_cast<std::size_t>(workers) : cores));
  const int per_job = share_cores ? static_cast<int>(std::max<std::size_t>(1, cores / threads)) : 1;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::size_t done = 0;
  std::exception_ptr first;
  std::mutex lock;
  auto work = [&] {
    omp_set_num_threads(per_job);
    for (std::size_t i; !failed && (i = next++) < count;) {
      try {
        job(i);
      } catch (...) {
        std::lock_guard<std::mutex> g(lock);
        if (!first) first = std::current_exception();
        failed = true;
        continue;
      }
      std::lock_guard<std::mutex> g(lock);
      ++done;
      if (progress) progress(done, count);
    }
  };
  const int caller_threads = omp_get_max_threads();  // the calling thread works too; give its setting back
  std::vector<std::thread> pool;
  for (std::size_t t = 0; t + 1 < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  omp_set_num_threads(caller_threads);
  if (first) std::rethrow_exception(first);
}

}  // namespace shearperm::pipeline
