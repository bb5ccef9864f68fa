// MpiSession where shearperm was built without MPI (CMake found none): always one rank; a process
// started by mpirun refuses to run, since every copy would compute and write the whole job.
#include "lbm/mpi_communicator.hpp"

#include <cstdio>
#include <cstdlib>

#include "core/error.hpp"

namespace shearperm::lbm {

MpiSession::MpiSession() : world_(std::make_unique<SerialCommunicator>()) {
  if (launched_by_mpi())
    throw RuntimeError("this shearperm was built without MPI, so mpirun would start independent copies of the whole job; install "
                       "libopenmpi-dev and rebuild, or run without mpirun");
}

MpiSession::~MpiSession() = default;

Communicator& MpiSession::world() { return *world_; }

void MpiSession::abort_all(const std::string& message, int exit_code) {
  std::fprintf(stderr, "%s\n", message.c_str());
  std::exit(exit_code);
}

}  // namespace shearperm::lbm
