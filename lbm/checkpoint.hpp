#pragma once
// Checkpoints of a flow solve, so that a killed `perm` run continues where it stopped and ends with
// the same result, bit for bit, as an uninterrupted run with the same thread count (the state is
// the populations at a convergence check plus the value the next check compares against).
//
// File: "SPLBMCK2", then little-endian u64 fingerprint, i64 step, f64 previous, u64 element size,
// u64 count, then count populations of that size, then u64 length and that many bytes of the
// solver's further state (the mode extrapolation's history). Written atomically (temporary file +
// rename). Format 1 (no further state) is refused.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

namespace shearperm::lbm {

struct Checkpoint {
  std::uint64_t fingerprint = 0;  // of the domain and the settings that shape the history
  long step = 0;                  // steps completed
  double previous = 0;            // the last convergence check's mean velocity
  std::uint64_t element_size = 0;  // 4 (float storage) or 8 (double)
  std::vector<unsigned char> populations;
  std::vector<unsigned char> solver_state;  // opaque to the file: what flow_solver needs besides the populations
};

/// Writes `c` to `path` atomically. Throws shearperm::RuntimeError when the file cannot be written.
void write_checkpoint(const std::filesystem::path& path, const Checkpoint& c);

/// Reads `path`; std::nullopt when it does not exist. Throws shearperm::InputError naming the file
/// for a truncated or foreign file.
std::optional<Checkpoint> read_checkpoint(const std::filesystem::path& path);

/// The step a checkpoint was written at, from its header alone; std::nullopt when the file does
/// not exist or is not a whole header.
std::optional<long> checkpoint_step(const std::filesystem::path& path);

}  // namespace shearperm::lbm
