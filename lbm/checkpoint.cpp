#include "lbm/checkpoint.hpp"

#include <fstream>
#include <iterator>

#include "core/atomic_file.hpp"
#include "core/binary_io.hpp"
#include "core/error.hpp"

namespace shearperm::lbm {
namespace {

constexpr char kMagic[8] = {'S', 'P', 'L', 'B', 'M', 'C', 'K', '2'};

template <class V>
void put(std::ostream& os, V v) {
  os.write(reinterpret_cast<const char*>(&v), sizeof v);  // x86-64 and aarch64 Linux: little-endian
}

template <class V>
bool get(std::istream& is, V& v) {
  return static_cast<bool>(is.read(reinterpret_cast<char*>(&v), sizeof v));
}

}  // namespace

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& c) {
  write_file_atomic(
      path,
      [&](std::ostream& os) {
        os.write(kMagic, sizeof kMagic);
        put(os, c.fingerprint);
        put(os, static_cast<std::int64_t>(c.step));
        put(os, c.previous);
        put(os, c.element_size);
        put(os, static_cast<std::uint64_t>(c.populations.size() / c.element_size));
        os.write(reinterpret_cast<const char*>(c.populations.data()), static_cast<std::streamsize>(c.populations.size()));
        put(os, static_cast<std::uint64_t>(c.solver_state.size()));
        os.write(reinterpret_cast<const char*>(c.solver_state.data()), static_cast<std::streamsize>(c.solver_state.size()));
      },
      true);
}

std::optional<Checkpoint> read_checkpoint(const std::filesystem::path& path) {
  std::ifstream is(path, std::ios::binary);
  if (!is) {
    if (!std::filesystem::exists(path)) return std::nullopt;
    throw InputError(path.string(), 0, "cannot read the checkpoint", "check its permissions");
  }
  const std::string hint = "delete it to start the run afresh";
  Checkpoint c;
  std::int64_t step = 0;
  std::uint64_t count = 0;
  read_magic(is, path.string(), std::string(kMagic, sizeof kMagic), "shearperm LBM checkpoint", hint);
  if (!get(is, c.fingerprint) || !get(is, step) || !get(is, c.previous) || !get(is, c.element_size) || !get(is, count) ||
      (c.element_size != 4 && c.element_size != 8))
    throw InputError(path.string(), 0, "truncated checkpoint header", hint);
  c.step = static_cast<long>(step);
  // a damaged count must not become a huge allocation: the populations are the rest of the file
  const std::uint64_t left = bytes_left(is);
  if (count > left / c.element_size)
    throw InputError(path.string(), 0, "truncated checkpoint: " + std::to_string(count) + " populations announced, " + std::to_string(left) + " bytes follow", hint);
  c.populations.resize(static_cast<std::size_t>(count * c.element_size));
  std::uint64_t state_bytes = 0;
  if (!is.read(reinterpret_cast<char*>(c.populations.data()), static_cast<std::streamsize>(c.populations.size())) || !get(is, state_bytes) ||
      state_bytes != bytes_left(is))
    throw InputError(path.string(), 0, "checkpoint size disagrees with its header (truncated or appended to)", hint);
  c.solver_state.resize(static_cast<std::size_t>(state_bytes));
  if (!is.read(reinterpret_cast<char*>(c.solver_state.data()), static_cast<std::streamsize>(c.solver_state.size())))
    throw InputError(path.string(), 0, "truncated checkpoint: the solver state is cut short", hint);
  return c;
}

std::optional<long> checkpoint_step(const std::filesystem::path& path) {
  std::ifstream is(path, std::ios::binary);
  char magic[sizeof kMagic];
  std::uint64_t fingerprint = 0;
  std::int64_t step = 0;
  if (!is || !is.read(magic, sizeof magic) || std::string(magic, sizeof magic) != std::string(kMagic, sizeof kMagic) ||
      !get(is, fingerprint) || !get(is, step))
    return std::nullopt;
  return static_cast<long>(step);
}

}  // namespace shearperm::lbm
