#include "shear/checkpoint.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/atomic_file.hpp"
#include "core/binary_io.hpp"
#include "core/error.hpp"
#include "core/hash.hpp"

namespace shearperm::shear {

std::uint64_t run_fingerprint(const std::filesystem::path& scene, const std::vector<std::string>& overrides, int threads) {
  std::ifstream in(scene, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  std::string all = text.str();
  for (const auto& s : overrides) all += "\n--set " + s;
  all += "\nthreads " + std::to_string(threads);
  return fnv1a(all.data(), all.size());
}

void write_checkpoint(const std::filesystem::path& path, const std::string& magic, std::uint64_t fingerprint,
                      const std::function<void(std::ostream&)>& body) {
  write_file_atomic(
      path,
      [&](std::ostream& os) {
        os.write(magic.data(), 8);
        os.write(reinterpret_cast<const char*>(&fingerprint), sizeof fingerprint);
        body(os);
      },
      true);
}

void read_checkpoint(const std::filesystem::path& path, const std::string& magic, std::uint64_t fingerprint,
                     const std::function<void(std::istream&)>& body, const std::string& hint) {
  std::ifstream is(path, std::ios::binary);
  read_magic(is, path.string(), magic, "checkpoint of this subcommand", hint + " (or resume with the build that wrote it)");
  std::uint64_t stored = 0;
  if (!is.read(reinterpret_cast<char*>(&stored), sizeof stored)) throw InputError(path.string(), 0, "not a checkpoint of this subcommand", hint);
  if (stored != fingerprint)
    throw InputError(path.string(), 0, "the checkpoint was written for another scene, --set or thread count",
                     "run with the same scene and options, or " + hint);
  try {
    body(is);
  } catch (const std::runtime_error& e) {
    throw InputError(path.string(), 0, e.what(), hint);
  } catch (const std::exception&) {  // a damaged length the body's own checks missed (std::bad_alloc, std::length_error)
    throw InputError(path.string(), 0, "damaged checkpoint (a length beyond memory)", hint);
  }
}

}  // namespace shearperm::shear
