#include "core/atomic_file.hpp"

#include <fstream>
#include <system_error>
#include <unistd.h>

#include "core/error.hpp"

namespace shearperm {
namespace fs = std::filesystem;

namespace {
fs::path temporary_beside(const fs::path& path) {
  fs::path tmp = path;
  tmp += ".tmp." + std::to_string(::getpid());
  return tmp;
}

void write_one(const fs::path& tmp, const PendingFile& f) {
  std::ofstream out(tmp, f.binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
  if (!out) throw RuntimeError(f.path.string() + ": cannot create the file; check that the directory exists and is writable");
  f.fill(out);
  out.flush();
  if (!out) throw RuntimeError(f.path.string() + ": write failed (disk full?)");
}
}  // namespace

void write_files_atomic(const std::vector<PendingFile>& files) {
  std::vector<fs::path> temps;
  try {
    for (const auto& f : files) {
      if (f.path.has_parent_path() && !fs::is_directory(f.path.parent_path()))
        // a folder named on the command line that is not there is the user's input, not the machine's
        throw InputError(f.path.string(), 0, "directory " + f.path.parent_path().string() + " does not exist", "create it first");
      temps.push_back(temporary_beside(f.path));
      write_one(temps.back(), f);
    }
    for (std::size_t i = 0; i < files.size(); ++i) fs::rename(temps[i], files[i].path);
  } catch (...) {
    std::error_code ec;
    for (const auto& t : temps) fs::remove(t, ec);
    throw;
  }
}

void write_file_atomic(const fs::path& path, const std::function<void(std::ostream&)>& fill, bool binary) {
  write_files_atomic({PendingFile{path, fill, binary}});
}

}  // namespace shearperm
