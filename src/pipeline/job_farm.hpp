#pragma once
// The campaign's independent jobs farmed over the ranks of an mpirun launch: rank 0 (the leader)
// holds the list of jobs still to do and hands them out as ranks ask for them; every rank runs
// its jobs on its own threads and sends each result back as text; the leader alone stores them
// (it owns the ledger: pipeline/stage_ledger.hpp), one by one as they arrive, so a killed farm
// resumes from the results that reached it. A job's result must not depend on which rank or
// thread ran it (the campaign's jobs are single-threaded, or like the LBM thread-count free), so
// the farm's results equal one process's. Ranks talk only through lbm::Communicator's text
// messages, which wait politely: an idle rank sleeps instead of spinning on a core.
#include <cstddef>
#include <functional>
#include <vector>

#include <nlohmann/json.hpp>

#include "lbm/communicator.hpp"

namespace shearperm::pipeline {

struct FarmSpec {
  int slots = 1;            // jobs this rank runs at once
  int threads_per_job = 1;  // OpenMP threads of each
};

/// Collective: every rank of `ranks` calls it. On the leader, `todo` names the jobs (any indices;
/// followers pass an empty list and get their jobs from the leader); job(i) computes job i on any
/// rank; store(i, result) runs on the leader's calling thread as each result arrives. When a job
/// throws, no further jobs are handed out; once every started job has ended the leader throws
/// shearperm::InputError (for a job's InputError) or shearperm::RuntimeError with "rank R: " and
/// the job's message, while the followers return (the caller then ends every rank). Followers
/// return when the leader has no job left for them. Returns, on the leader, how many jobs each rank
/// ran (empty on the followers).
std::vector<long> farm_jobs(lbm::Communicator& ranks, const std::vector<std::size_t>& todo, const FarmSpec& spec,
               const std::function<nlohmann::json(std::size_t)>& job, const std::function<void(std::size_t, const nlohmann::json&)>& store);

}  // namespace shearperm::pipeline
