#pragma once
// Many small independent solves at once: `workers` threads take jobs from a shared counter, each
// job single-threaded (OpenMP set to one thread in the worker), so that two cores run two cell
// solves rather than one solve on two threads; with fewer jobs than cores, jobs whose result does
// not depend on the thread count (the LBM's) may share out the idle cores. Results do not depend on
// the order jobs run in.
#include <cstddef>
#include <functional>

namespace shearperm::pipeline {

/// Runs job(0) ... job(count - 1) on `workers` threads (0: one per core), calling progress(done,
/// count) after each from the finishing thread (serialized). The first exception a job throws is
/// rethrown after every started job has finished; jobs not yet started are not run. With
/// `share_cores`, each worker's OpenMP gets cores / workers threads (at least one). `cores`: those
/// this process may use (0: the machine's; less where several MPI ranks share the machine).
void run_jobs(std::size_t count, int workers, const std::function<void(std::size_t)>& job,
              const std::function<void(std::size_t, std::size_t)>& progress = {}, bool share_cores = false, int cores = 0);

}  // namespace shearperm::pipeline
