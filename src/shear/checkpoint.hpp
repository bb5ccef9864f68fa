#pragma once
// Checkpoint files of the long runs (the compaction, the shear, a `dem` scene): an 8-byte magic (7
// bytes of kind, 1 of format version), the run's fingerprint, then the run's own state; written
// atomically and fsynced, so that a kill at any moment leaves the last whole checkpoint.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace shearperm::shear {

/// A run's identity for its checkpoints: the scene text, the overrides and the thread count
/// (another count sums forces in another order: not the same run).
std::uint64_t run_fingerprint(const std::filesystem::path& scene, const std::vector<std::string>& overrides, int threads);

/// Writes `magic`, the fingerprint, then `body`.
void write_checkpoint(const std::filesystem::path& path, const std::string& magic, std::uint64_t fingerprint,
                      const std::function<void(std::ostream&)>& body);
/// Checks the magic and the fingerprint, then lets `body` read the rest. Throws InputError naming
/// the file, with `hint`, for another kind of file or format version (an older build's), another
/// run, or a truncated one (body's runtime_error).
void read_checkpoint(const std::filesystem::path& path, const std::string& magic, std::uint64_t fingerprint,
                     const std::function<void(std::istream&)>& body, const std::string& hint);

}  // namespace shearperm::shear
