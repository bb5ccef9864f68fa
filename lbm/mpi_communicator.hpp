#pragma once
// The Communicator of lbm/communicator.hpp over MPI (Debian's OpenMPI), built only where CMake
// finds MPI (target shearperm_lbm_mpi). MPI is started only when the process was launched by an
// MPI launcher (mpirun, srun): a plain `shearperm` runs as one rank without touching MPI.
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "lbm/communicator.hpp"

namespace shearperm::lbm {

/// MPI for the life of the object, when the environment says an MPI launcher started this process
/// (OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK set); otherwise nothing. Throws
/// shearperm::RuntimeError when MPI_Init_thread fails.
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  bool active() const { return active_; }
  /// The world's communicator (one rank when MPI is not active).
  Communicator& world();
  /// Ends every rank's run after one rank failed: prints `message` as one line on stderr and aborts
  /// the job with `exit_code` (no rank is left waiting in a collective; mpirun adds its own notice).
  /// Ranks other than 0 wait half a second first, so that an error every rank meets prints once.
  [[noreturn]] void abort_all(const std::string& message, int exit_code);

 private:
  bool active_ = false;
  std::unique_ptr<Communicator> world_;
};

/// Whether this process was started by an MPI launcher (see MpiSession).
inline bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

/// This process's rank as its launcher set it (0 without one), readable before MPI starts: a
/// command line that every rank rejects alike is reported by rank 0 alone.
inline int launcher_rank() {
  for (const char* v : {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"})
    if (const char* s = std::getenv(v)) return std::atoi(s);
  return 0;
}

}  // namespace shearperm::lbm
