#pragma once
// Many small independent solves at once: `workers` threads take jobs from a shared counter, each
// job single-threaded (OpenMP set to one thread in the worker), so that two cores run two cell
// solves rather than one solve on two threads. Results do not depend on the order jobs run in.
#include <cstddef>
#include <functional>

namespace shearperm::pipeline {

/// Runs job(0) ... job(count - 1) on `workers` threads (0: one per core), calling progress(done,
/// count) after each from the finishing thread (serialized). The first exception a job throws is
/// rethrown after every started job has finished; jobs not yet started are not run.
void run_jobs(std::size_t count, int workers, const std::function<void(std::size_t)>& job,
              const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace shearperm::pipeline
