#include "common.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <thread>

#include <omp.h>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/parse.hpp"

namespace shearperm::app {

voxel::Box parse_box(const std::string& text, const std::string& option) {
  const auto v = parse_double_list<6>(text, ',', SourcePos{option, 0}, option);
  return voxel::Box{{v[0], v[1], v[2]}, {v[3], v[4], v[5]}};
}

PackingFrame resolve_frame(const voxel::Packing& packing, const std::string& packing_path, const std::string& box_option,
                           const std::string& periodic_option, const std::string& cell_option) {
  PackingFrame f;
  if (!box_option.empty()) f.box = parse_box(box_option, "--box");
  else if (packing.box) f.box = *packing.box;
  else throw InputError(packing_path, 0, "no --box given and the file has no '# box:' line", "pass --box x0,y0,z0,x1,y1,z1");
  f.periodic = periodic_option.empty() ? packing.periodic : voxel::parse_periodic_axes(periodic_option, "--periodic");
  f.cell = !cell_option.empty() ? std::optional<voxel::Box>(parse_box(cell_option, "--cell")) : packing.box;
  return f;
}

int ranks_on_this_machine(const lbm::Communicator& world) {
  if (!world.distributed()) return 1;
  for (const char* v : {"OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS", "SLURM_NTASKS_PER_NODE"})
    if (const char* s = std::getenv(v)) return std::max(1, std::atoi(s));
  return world.size();
}

int cores_per_rank(const lbm::Communicator& world) {
  const int share = std::max(1, static_cast<int>(std::max(1u, std::thread::hardware_concurrency())) / ranks_on_this_machine(world));
  return std::min(share, omp_get_max_threads());  // --threads / OMP_NUM_THREADS cap it
}

void emit_json(const nlohmann::json& result, const std::string& out_path) {
  const std::string text = result.dump(2) + "\n";
  if (!out_path.empty()) write_file_atomic(out_path, [&](std::ostream& out) { out << text; });
  std::cout << text << std::flush;
}

int run_program(const std::vector<std::string>& args, const std::filesystem::path& stderr_file) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw RuntimeError("cannot start " + args.at(0));
  if (pid == 0) {
    if (!stderr_file.empty()) {
      ::dup2(STDERR_FILENO, STDOUT_FILENO);  // its progress goes to our stderr, never into our JSON on stdout
      const int fd = ::open(stderr_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) ::dup2(fd, STDERR_FILENO), ::close(fd);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

}  // namespace shearperm::app
